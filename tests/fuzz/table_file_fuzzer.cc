// Copyright 2026 The spherecover Authors.
// libFuzzer target: spherecover-table/1 covering tables
// (CoveringTableFromJson, table.h). Accepted rows are written back with
// CoveringTableToJson and must be read back, the same number of rows.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_common.h"
#include "spherecover/cover/table.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using spherecover::CoveringTableRow;
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<CoveringTableRow> rows;
  spherecover::TableProvenance provenance;
  if (!spherecover::fuzz::RunParser("CoveringTableFromJson", [&] {
        rows = spherecover::CoveringTableFromJson(text, "fuzz.json", &provenance);
      })) {
    return 0;
  }
  const std::string written = spherecover::CoveringTableToJson(rows, provenance);
  spherecover::fuzz::MustReadBack("CoveringTableToJson round trip", [&] {
    const auto again = spherecover::CoveringTableFromJson(written, "roundtrip.json");
    if (again.size() != rows.size()) {
      spherecover::fuzz::Fail("CoveringTableToJson round trip", "a different row count");
    }
  });
  return 0;
}
