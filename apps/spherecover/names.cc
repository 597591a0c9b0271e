// Copyright 2026 The spherecover Authors.
// Names the user mistyped: a subcommand or a flag that does not exist, with
// the nearest known name as a suggestion.
#include <algorithm>
#include <string>
#include <vector>

#include "commands.h"

namespace spherecover::app {
namespace {

// Edit distance with adjacent transpositions (the optimal string alignment
// distance): "--esp" is one step from "--eps", as a typist would count.
std::size_t EditDistance(const std::string& a, const std::string& b) {
  const std::size_t m = a.size(), n = b.size();
  std::vector<std::vector<std::size_t>> d(m + 1, std::vector<std::size_t>(n + 1));
  for (std::size_t i = 0; i <= m; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= n; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= m; ++i) {
    for (std::size_t j = 1; j <= n; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[m][n];
}

}  // namespace

std::string NearestName(const std::string& word, const std::vector<std::string>& names) {
  std::string best;
  std::size_t best_distance = 0;
  for (const std::string& name : names) {
    const std::size_t d = EditDistance(word, name);
    if (best.empty() || d < best_distance) {
      best = name;
      best_distance = d;
    }
  }
  // A third of the word may differ ("--esp" for "--eps", "covr" for
  // "cover"); beyond that a suggestion is noise.
  return !best.empty() && best_distance <= std::max<std::size_t>(1, word.size() / 3) ? best : "";
}

std::string UnknownFlag(const CLI::App& sub, const std::vector<std::string>& args) {
  std::vector<std::string> known;
  for (const CLI::Option* o : sub.get_options()) {
    for (const std::string& l : o->get_lnames()) known.push_back("--" + l);
  }
  for (const std::string& a : args) {
    if (a == "--") break;  // the rest are values
    if (a.rfind("--", 0) != 0 || a.size() == 2) continue;
    const std::string name = a.substr(0, a.find('='));
    if (std::find(known.begin(), known.end(), name) != known.end()) continue;
    const std::string near = NearestName(name, known);
    return "unknown option '" + name + "' for " + sub.get_name() +
           (near.empty() ? "" : " (did you mean " + near + "?)") + "; see spherecover " +
           sub.get_name() + " --help";
  }
  return "";
}

CLI::Validator OneOf(std::vector<std::string> values,
                     std::vector<std::pair<std::string, std::string>> aliases) {
  std::string list;
  for (std::size_t i = 0; i < values.size(); ++i) {
    list += (i == 0 ? "" : i + 1 == values.size() ? " or " : ", ") + values[i];
  }
  return CLI::Validator(
      [values, aliases, list](std::string& s) {
        if (std::find(values.begin(), values.end(), s) != values.end()) return std::string();
        for (const auto& [alias, value] : aliases) {
          if (s == alias) {
            s = value;
            return std::string();
          }
        }
        std::vector<std::string> known = values;
        for (const auto& alias : aliases) known.push_back(alias.first);
        const std::string near = NearestName(s, known);
        return "must be one of " + list + ", got '" + s + "'" +
               (near.empty() ? std::string() : " (did you mean " + near + "?)");
      },
      "{" + list + "}");
}

}  // namespace spherecover::app
