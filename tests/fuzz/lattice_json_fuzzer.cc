// Copyright 2026 The spherecover Authors.
// libFuzzer target: spherecover-lattice/1 JSON (LatticeFromJson,
// lattice_io.h). An accepted lattice is written back with LatticeToJson and
// must be read back, with the same dimension and Gram matrix.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "fuzz_common.h"
#include "spherecover/lattice/lattice_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using spherecover::Lattice;
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::optional<Lattice> lattice;
  if (!spherecover::fuzz::RunParser("LatticeFromJson", [&] {
        lattice.emplace(spherecover::LatticeFromJson(text, "fuzz.json"));
      })) {
    return 0;
  }
  const std::string written = spherecover::LatticeToJson(*lattice);
  spherecover::fuzz::MustReadBack("LatticeToJson round trip", [&] {
    const Lattice again = spherecover::LatticeFromJson(written, "roundtrip.json");
    if (again.dim() != lattice->dim() || again.gram() != lattice->gram()) {
      spherecover::fuzz::Fail("LatticeToJson round trip", "a different Gram matrix:\n" + written);
    }
  });
  return 0;
}
