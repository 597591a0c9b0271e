// Copyright 2026 The spherecover Authors.
// The list arguments of the grid commands (table, study): commas and
// ranges, each item checked and named in the error.
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>

#include "commands.h"
#include "spherecover/core/error.h"

namespace spherecover::app {
namespace {

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

int ParseDim(const std::string& flag, const std::string& s, const std::string& item) {
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 3) {
    throw InvalidArgumentError(flag + ": '" + item + "' is not a dimension or a range a-b");
  }
  const int n = std::stoi(s);
  if (n < 1 || n > 24) {
    throw InvalidArgumentError(flag + ": " + s + " is outside 1-24 (in '" + item + "')");
  }
  return n;
}

// 1e6 rather than 1e+06 in messages; small bounds as they are.
std::string BoundText(double x) {
  std::ostringstream os;
  const double e = std::log10(x);
  if (x >= 1e5 && e == std::floor(e)) {
    os << "1e" << static_cast<int>(e);
  } else {
    os << x;
  }
  return os.str();
}

}  // namespace

std::vector<std::string> SplitCommas(const std::string& s) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(s);
  while (std::getline(in, item, ',')) out.push_back(Trim(item));
  // "" and "a," have an empty item, which the parsers refuse by name.
  if (s.empty() || s.back() == ',') out.push_back("");
  return out;
}

std::vector<int> ParseDims(const std::string& text, const std::string& flag) {
  std::set<int> dims;
  for (const std::string& item : SplitCommas(text)) {
    const auto dash = item.find('-');
    if (dash == std::string::npos) {
      dims.insert(ParseDim(flag, item, item));
    } else {
      const int a = ParseDim(flag, Trim(item.substr(0, dash)), item);
      const int b = ParseDim(flag, Trim(item.substr(dash + 1)), item);
      if (a > b) throw InvalidArgumentError(flag + ": '" + item + "' is an empty range");
      for (int n = a; n <= b; ++n) dims.insert(n);
    }
  }
  return {dims.begin(), dims.end()};
}

std::vector<double> ParseNumberList(const std::string& flag, const std::string& text, double lo,
                                    bool lo_included, double hi) {
  std::set<double> values;
  for (const std::string& item : SplitCommas(text)) {
    char* end = nullptr;
    errno = 0;
    const double v = item.empty() ? 0.0 : std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size()) {
      throw InvalidArgumentError(flag + ": '" + item + "' is not a number");
    }
    if (!std::isfinite(v) || (lo_included ? v < lo : !(v > lo)) || v > hi) {
      throw InvalidArgumentError(flag + ": " + item + " must be finite, " +
                                 (lo_included ? ">= " : "> ") + BoundText(lo) +
                                 " and <= " + BoundText(hi));
    }
    values.insert(v);
  }
  return {values.begin(), values.end()};
}

std::vector<double> ParseVector(const std::string& flag, const std::string& text) {
  std::vector<double> x;
  const std::vector<std::string> items = SplitCommas(text);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string& item = items[i];
    const std::string where = "item " + std::to_string(i + 1) + " of '" + text + "'";
    if (item.empty()) throw InvalidArgumentError(flag + ": " + where + " is empty");
    char* end = nullptr;
    errno = 0;
    // strtod also reads hexadecimal, "inf" and "nan", which no coordinate
    // is meant to be.
    const double v = item.find_first_not_of("0123456789+-.eE") == std::string::npos
                         ? std::strtod(item.c_str(), &end)
                         : 0.0;
    if (end != item.c_str() + item.size()) {
      throw InvalidArgumentError(flag + ": " + where + ", '" + item + "', is not a decimal number");
    }
    if (!std::isfinite(v)) {
      throw InvalidArgumentError(flag + ": " + where + ", '" + item + "', is not finite");
    }
    x.push_back(v);
  }
  return x;
}

}  // namespace spherecover::app
