// Copyright 2026 The spherecover Authors.
// libFuzzer target: spherecover-cover/1 cover files (CoverFromJson,
// cover_io.h). An accepted cover is written back with CoverToJson and must
// be read back with the same ball, radius, eps and centres.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "fuzz_common.h"
#include "spherecover/cover/cover_io.h"

namespace {
bool Same(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && a == b;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using spherecover::BallCover;
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::optional<BallCover> cover;
  spherecover::Provenance provenance;
  if (!spherecover::fuzz::RunParser("CoverFromJson", [&] {
        cover.emplace(spherecover::CoverFromJson(text, "fuzz.json", &provenance));
      })) {
    return 0;
  }
  const std::string written = spherecover::CoverToJson(*cover, provenance);
  spherecover::fuzz::MustReadBack("CoverToJson round trip", [&] {
    const BallCover again = spherecover::CoverFromJson(written, "roundtrip.json");
    if (!Same(again.ball.center, cover->ball.center) || again.ball.radius != cover->ball.radius ||
        again.eps != cover->eps || !Same(again.centers, cover->centers) ||
        !Same(again.ball.P, cover->ball.P)) {
      spherecover::fuzz::Fail("CoverToJson round trip", "a different cover:\n" + written);
    }
  });
  return 0;
}
