// Copyright 2026 The spherecover Authors.
// Reading the project's JSON files (private): parsing and typed field access,
// each failure a DataFileError that names the file and the field. Shared by
// the cover, table, lattice and study readers so that they report alike.
#ifndef SPHERECOVER_CORE_JSON_INTERNAL_H_
#define SPHERECOVER_CORE_JSON_INTERNAL_H_

#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "spherecover/core/error.h"

namespace spherecover::internal {

// nlohmann's messages start with its exception id ("[json.exception.
// parse_error.101] parse error at line 1, ..."), which means nothing to a
// user; the rest names the line and column.
inline std::string WithoutJsonExceptionId(const std::string& what) {
  if (what.rfind("[json.exception.", 0) == 0) {
    const auto end = what.find("] ");
    if (end != std::string::npos) return what.substr(end + 2);
  }
  return what;
}

// The deepest nesting of arrays and objects a project file may have. The
// project's files nest at most 5 levels (the study's store); the limit is
// far above that and far below what recursion in dump(), comparison or a
// copy survives (a value nested ~70,000 deep overflowed the stack while an
// error message was being built).
inline constexpr int kMaxJsonDepth = 64;

// A short form of v for a message: its JSON text, cut after 80 characters,
// so that a wrong value of a large field does not flood the terminal.
inline std::string Shown(const nlohmann::json& v) {
  std::string s = v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (s.size() > 80) s = s.substr(0, 77) + "... (" + std::to_string(s.size()) + " characters)";
  return s;
}

// Parses text (the contents of file); "not valid JSON: <why>" otherwise.
// NaN and Infinity literals are syntax errors; numbers too large for a
// double arrive as inf and are caught by Number(). Refused as well, with the
// field's path: nesting deeper than kMaxJsonDepth, and a key that appears
// twice in one object (nlohmann would keep the last silently, so a file
// could say two things of one field).
inline nlohmann::json ParseJson(const std::string& text, const std::string& file) {
  using Event = nlohmann::json::parse_event_t;
  // The open containers, outermost first: for an object the keys seen so
  // far and the current one, so that the error names the field's
  // path ("provenance.seed", "rows[].ratio").
  struct Open {
    bool object;
    std::set<std::string> keys;
    std::string current;
  };
  std::vector<Open> open;
  auto field = [&open] {
    std::string f;
    int arrays = 0;  // a run of nested arrays is shown as "[]" and its length
    auto close_run = [&] {
      f += arrays <= 3 ? std::string("[][][]").substr(0, 2 * arrays)
                       : "[]...[] (" + std::to_string(arrays) + " arrays)";
      arrays = 0;
    };
    for (const Open& o : open) {
      if (!o.object) {
        ++arrays;
        continue;
      }
      close_run();
      if (!o.current.empty()) f += (f.empty() ? "" : ".") + o.current;
    }
    close_run();
    return f;
  };
  const nlohmann::json::parser_callback_t check = [&](int /*depth*/, Event event,
                                                      nlohmann::json& parsed) {
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        if (static_cast<int>(open.size()) >= kMaxJsonDepth) {
          throw DataFileError(file, field(),
                              "nested deeper than " + std::to_string(kMaxJsonDepth) +
                                  " levels of arrays and objects");
        }
        open.push_back({event == Event::object_start, {}, {}});
        break;
      case Event::object_end:
      case Event::array_end:
        if (!open.empty()) open.pop_back();
        break;
      case Event::key:
        if (!open.empty() && parsed.is_string()) {
          Open& o = open.back();
          o.current = parsed.get<std::string>();
          if (!o.keys.insert(o.current).second) {
            throw DataFileError(file, field(), "appears twice in one object");
          }
        }
        break;
      case Event::value:
        break;
    }
    return true;
  };
  try {
    return nlohmann::json::parse(text, check);
  } catch (const nlohmann::json::exception& e) {  // parse_error, out_of_range
    throw DataFileError(file, "", "not valid JSON: " + WithoutJsonExceptionId(e.what()));
  }
}

// j[name], reported as field when missing (or when j is not an object).
inline const nlohmann::json& Field(const nlohmann::json& j, const std::string& name,
                                   const std::string& field, const std::string& file) {
  if (!j.is_object() || !j.contains(name)) throw DataFileError(file, field, "missing");
  return j.at(name);
}
inline const nlohmann::json& Field(const nlohmann::json& j, const std::string& name,
                                   const std::string& file) {
  return Field(j, name, name, file);
}

inline double Number(const nlohmann::json& v, const std::string& field, const std::string& file) {
  if (!v.is_number()) throw DataFileError(file, field, "expected a number, got " + Shown(v));
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw DataFileError(file, field, "not a finite number: " + Shown(v));
  return x;
}

inline std::int64_t Integer(const nlohmann::json& v, const std::string& field,
                            const std::string& file) {
  if (!v.is_number_integer()) {
    throw DataFileError(file, field, "expected an integer, got " + Shown(v));
  }
  if (v.is_number_unsigned() &&
      v.get<std::uint64_t>() >
          static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
    throw DataFileError(file, field, "integer out of range: " + Shown(v));
  }
  return v.get<std::int64_t>();
}

inline std::string String(const nlohmann::json& v, const std::string& field,
                          const std::string& file) {
  if (!v.is_string()) throw DataFileError(file, field, "expected a string, got " + Shown(v));
  return v.get<std::string>();
}

}  // namespace spherecover::internal

#endif  // SPHERECOVER_CORE_JSON_INTERNAL_H_
