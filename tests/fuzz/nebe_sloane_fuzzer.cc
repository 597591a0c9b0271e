// Copyright 2026 The spherecover Authors.
// libFuzzer target: the Nebe-Sloane catalogue format (LatticeFromNebeSloane,
// lattice_io.h). An accepted lattice is written back with
// LatticeToNebeSloane, full and lower-triangular, and both must be read back
// with the same Gram matrix.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include "fuzz_common.h"
#include "spherecover/lattice/lattice_io.h"

namespace {
constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using spherecover::Lattice;
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::optional<Lattice> lattice;
  if (!spherecover::fuzz::RunParser("LatticeFromNebeSloane", [&] {
        lattice.emplace(spherecover::LatticeFromNebeSloane(text, "fuzz", "fuzz.gram"));
      })) {
    return 0;
  }
  for (bool lower : {false, true}) {
    const std::string written = spherecover::LatticeToNebeSloane(*lattice, lower);
    spherecover::fuzz::MustReadBack("LatticeToNebeSloane round trip", [&] {
      const Lattice again = spherecover::LatticeFromNebeSloane(written, "fuzz", "roundtrip.gram");
      // Exact Grams must come back exactly. A floating one is written with 17
      // significant digits, which the reader takes as the exact decimal it
      // spells (the format cannot say "floating"); Rational::ToDouble rounds
      // twice, so allow a few ulps there.
      bool same = again.dim() == lattice->dim();
      if (same && lattice->exact_gram()) {
        same = again.gram() == lattice->gram();
      } else if (same) {
        const Eigen::ArrayXXd a = lattice->gram().array();
        same = ((again.gram().array() - a).abs() <= 4 * kEpsilon * a.abs()).all();
      }
      if (!same) {
        spherecover::fuzz::Fail("LatticeToNebeSloane round trip",
                                "a different Gram matrix:\n" + written);
      }
    });
  }
  return 0;
}
