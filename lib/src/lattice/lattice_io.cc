// Copyright 2026 The spherecover Authors.
#include "spherecover/lattice/lattice_io.h"

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "core/data_file_internal.h"
#include "core/json_internal.h"
#include "spherecover/core/error.h"

namespace spherecover {
namespace {

using nlohmann::json;

// Nebe-Sloane tokens (and file names) are arbitrary bytes: dumping them into
// a message (or a file) must not throw json::type_error 316 on invalid UTF-8.
constexpr auto kReplaceInvalidUtf8 = json::error_handler_t::replace;
// Values in messages, cut short (internal::Shown).
std::string Dump(const json& v) { return internal::Shown(v); }

json RationalOrDouble(const std::optional<Rational>& exact, double value) {
  if (exact) return exact->ToString();
  return value;
}

// Families are stored by name so that the fast decoder can be reattached.
LatticeFamily FamilyFromString(const std::string& s, const std::string& file) {
  for (LatticeFamily f :
       {LatticeFamily::kGeneric, LatticeFamily::kZn, LatticeFamily::kAn, LatticeFamily::kAnStar,
        LatticeFamily::kDn, LatticeFamily::kDnStar, LatticeFamily::kE8, LatticeFamily::kLeech}) {
    if (s == ToString(f)) return f;
  }
  throw DataFileError(file, "family", "unknown family '" + s + "'");
}

RadiusCertificate CertificateFromString(const std::string& s, const std::string& file) {
  for (RadiusCertificate c : {RadiusCertificate::kComputed, RadiusCertificate::kLiterature,
                              RadiusCertificate::kLowerBound, RadiusCertificate::kUpperBound}) {
    if (s == ToString(c)) return c;
  }
  throw DataFileError(file, "certificate",
                      "'" + s + "' is not one of computed, literature, lower_bound, upper_bound");
}

const json& Field(const json& j, const char* name, const std::string& file) {
  if (!j.contains(name)) throw DataFileError(file, name, "missing");
  return j.at(name);
}

std::string StringField(const json& j, const char* name, const std::string& file) {
  const json& v = Field(j, name, file);
  if (!v.is_string()) throw DataFileError(file, name, "expected a string, got " + Dump(v));
  return v.get<std::string>();
}

// An optional string field: `fallback` when absent, DataFileError when not a
// string (json::value() would throw a json::type_error instead).
std::string OptionalStringField(const json& j, const char* name, const std::string& fallback,
                                const std::string& file) {
  return j.contains(name) ? StringField(j, name, file) : fallback;
}

// Rational::Parse, for text that is a plausible rational: a decimal exponent
// of more than six digits is refused here, before Parse sees it (Parse sums
// the exponent into a long and must not be handed one near LONG_MIN).
std::optional<Rational> ParseRational(const std::string& s) {
  const auto e = s.find_first_of("eE");
  if (e != std::string::npos) {
    std::size_t digits = 0;
    for (std::size_t i = e + 1; i < s.size(); ++i) {
      if (std::isdigit(static_cast<unsigned char>(s[i])) && ++digits > 6) return std::nullopt;
    }
  }
  return Rational::Parse(s);
}

double NumberField(const json& v, const std::string& field, const std::string& file) {
  double x = 0;
  if (v.is_number()) {
    x = v.get<double>();
  } else if (v.is_string()) {
    const std::string s = v.get<std::string>();
    std::string why = "not a number: '" + s + "'";
    std::optional<Rational> q;
    try {
      q = ParseRational(s);
    } catch (const std::exception& e) {
      why = e.what();
    }
    if (q) {
      x = q->ToDouble();
    } else {
      // Decimals too long for a 64-bit rational are still valid numbers;
      // strtod's other forms (hexadecimal "0x10", "inf", "nan") are not.
      if (s.find_first_not_of("0123456789+-.eE") != std::string::npos) {
        throw DataFileError(file, field, why);
      }
      char* end = nullptr;
      x = std::strtod(s.c_str(), &end);
      // The whole token, embedded NULs included ("1\0\0" is not a number).
      if (end == s.c_str() || end != s.c_str() + s.size()) throw DataFileError(file, field, why);
    }
  } else {
    throw DataFileError(file, field, "expected a number, got " + Dump(v));
  }
  if (!std::isfinite(x)) throw DataFileError(file, field, "not a finite number: " + Dump(v));
  return x;
}

std::optional<Rational> ExactField(const json& v) {
  if (!v.is_string()) return std::nullopt;
  try {
    return ParseRational(v.get<std::string>());
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

void CheckClose(double stored, double implied, double rel, const std::string& file,
                const std::string& field) {
  if (!(std::abs(stored - implied) <= rel * std::max(1.0, std::abs(implied)))) {
    std::ostringstream os;
    os.precision(12);
    os << "stored value " << stored << " disagrees with " << implied
       << " implied by the Gram matrix";
    throw DataFileError(file, field, os.str());
  }
}

// A floating coordinate that is a rational with a small denominator to
// within rounding (deep holes are vertices of a rational Voronoi cell) is
// stored as that rational, so regenerated files do not differ in the last
// bits from one machine to another. Continued fractions, den <= 10^6.
json SnapCoordinate(double x) {
  double r = x;
  long long p0 = 0, q0 = 1, p1 = 1, q1 = 0;
  for (int k = 0; k < 40; ++k) {
    const double a = std::floor(r);
    if (std::abs(a) > 1e12) break;
    const long long ai = static_cast<long long>(a);
    const long long p2 = ai * p1 + p0, q2 = ai * q1 + q0;
    if (q2 > 1000000) break;
    p0 = p1;
    q0 = q1;
    p1 = p2;
    q1 = q2;
    if (std::abs(static_cast<double>(p1) / static_cast<double>(q1) - x) <=
        1e-12 * std::max(1.0, std::abs(x))) {
      return Rational(p1, q1).ToString();
    }
    const double frac = r - a;
    if (frac < 1e-15) break;
    r = 1.0 / frac;
  }
  return x;
}

// The Lattice constructors validate the Gram matrix; their message is
// re-thrown as a DataFileError naming the file and the field.
Lattice ValidatedLattice(const std::string& name, bool use_exact, const RationalMatrix& rg,
                         const Eigen::MatrixXd& dg, const std::string& file, const char* field) {
  try {
    Lattice l = use_exact ? Lattice(name, rg) : Lattice(name, dg);
    // Finite entries near the ends of the double range can still give an
    // infinite Gram (the constructor symmetrises as (G + G') / 2) or a
    // determinant that overflows or underflows; no later computation can
    // use such a lattice.
    if (!l.gram().allFinite() || !std::isfinite(l.det()) || !(l.det() > 0)) {
      std::ostringstream os;
      os << "entries too large or too small for double precision (det = " << l.det() << ")";
      throw DataFileError(file, field, os.str());
    }
    // A floating Gram passes the constructor's Cholesky test when it is
    // singular up to rounding (pivots of 1e-16); such a matrix is positive
    // definite only by accident of rounding, and the same entries written
    // exactly are rejected. Require the smallest eigenvalue to stand clear
    // of rounding: lambda_min > 16 n eps lambda_max.
    if (!use_exact) {
      const Eigen::VectorXd lambda =
          Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(l.gram(), Eigen::EigenvaluesOnly)
              .eigenvalues();
      const double tol =
          16.0 * l.dim() * std::numeric_limits<double>::epsilon() * lambda.maxCoeff();
      if (!(lambda.minCoeff() > tol)) {
        std::ostringstream os;
        os.precision(3);
        os << "numerically singular: smallest eigenvalue " << lambda.minCoeff()
           << " against largest " << lambda.maxCoeff();
        throw DataFileError(file, field, os.str());
      }
    }
    return l;
  } catch (const InvalidArgumentError& e) {
    const std::string why = e.what();
    const auto colon = why.find(": ");
    throw DataFileError(file, field, colon == std::string::npos ? why : why.substr(colon + 2));
  } catch (const OverflowError& e) {
    throw DataFileError(file, field,
                        std::string("entries too large for exact arithmetic: ") + e.what());
  }
}

}  // namespace

std::string LatticeToJson(const Lattice& l) {
  json j;
  j["format"] = kLatticeFormat;
  j["name"] = l.name();
  j["aliases"] = l.aliases();
  j["dim"] = l.dim();
  j["construction"] = l.construction();
  j["family"] = ToString(l.family());
  const int n = l.dim();
  json gram = json::array();
  for (int i = 0; i < n; ++i) {
    json row = json::array();
    for (int k = 0; k < n; ++k) {
      if (l.exact_gram()) {
        row.push_back((*l.exact_gram())(i, k).ToString());
      } else {
        row.push_back(l.gram()(i, k));
      }
    }
    gram.push_back(row);
  }
  j["gram"] = gram;
  j["gram_exact"] = l.exact_gram().has_value();
  j["det"] = RationalOrDouble(l.exact_det(), l.det());
  if (l.min_norm()) j["min_norm"] = RationalOrDouble(l.exact_min_norm(), *l.min_norm());
  if (const auto& rho = l.covering_radius()) {
    j["covering_radius_squared"] = RationalOrDouble(rho->squared_exact, rho->squared);
    j["certificate"] = ToString(rho->certificate);
    j["source"] = rho->source;
    if (rho->deep_hole.size() == n) {
      const Eigen::VectorXd c = l.Coefficients(rho->deep_hole);
      json coeffs = json::array();
      for (int i = 0; i < n; ++i) coeffs.push_back(SnapCoordinate(c(i)));
      j["deep_hole_coefficients"] = coeffs;
    }
  }
  if (const auto t = l.thickness()) {
    j["thickness"] = *t;
    j["normalized_thickness"] = *l.normalized_thickness();
  }
  if (l.natural_basis().size() > 0) {
    json m = json::array();
    for (int r = 0; r < l.natural_basis().rows(); ++r) {
      json row = json::array();
      for (int c = 0; c < n; ++c) row.push_back(l.natural_basis()(r, c));
      m.push_back(row);
    }
    j["natural_basis"] = m;
  }
  return j.dump(1, ' ', false, kReplaceInvalidUtf8) + "\n";
}

Lattice LatticeFromJson(const std::string& text, const std::string& file) {
  const json j = internal::ParseJson(text, file);
  if (!j.is_object()) throw DataFileError(file, "", "expected a JSON object");
  const std::string format = StringField(j, "format", file);
  if (format != kLatticeFormat) {
    throw DataFileError(
        file, "format",
        "unknown format version '" + format + "' (expected '" + kLatticeFormat + "')");
  }
  const std::string name = StringField(j, "name", file);
  const json& dim_j = Field(j, "dim", file);
  if (!dim_j.is_number_integer() || dim_j.get<long long>() < 1 || dim_j.get<long long>() > 64) {
    throw DataFileError(file, "dim", "expected an integer from 1 to 64, got " + Dump(dim_j));
  }
  const int n = dim_j.get<int>();
  const json& g = Field(j, "gram", file);
  if (!g.is_array() || static_cast<int>(g.size()) != n) {
    throw DataFileError(file, "gram",
                        "expected " + std::to_string(n) + " rows for dim " + std::to_string(n) +
                            ", got " + (g.is_array() ? std::to_string(g.size()) : Dump(g)));
  }
  bool exact = true;
  if (j.contains("gram_exact")) {
    if (!j.at("gram_exact").is_boolean()) {
      throw DataFileError(file, "gram_exact",
                          "expected true or false, got " + Dump(j.at("gram_exact")));
    }
    exact = j.at("gram_exact").get<bool>();
  }
  RationalMatrix rg(n, n);
  Eigen::MatrixXd dg(n, n);
  bool all_rational = true;
  for (int r = 0; r < n; ++r) {
    if (!g[r].is_array() || static_cast<int>(g[r].size()) != n) {
      throw DataFileError(
          file, "gram",
          "row " + std::to_string(r) + " does not have " + std::to_string(n) + " entries");
    }
    for (int c = 0; c < n; ++c) {
      const std::string field = "gram[" + std::to_string(r) + "][" + std::to_string(c) + "]";
      dg(r, c) = NumberField(g[r][c], field, file);
      const auto q = ExactField(g[r][c]);
      if (q) {
        rg(r, c) = *q;
      } else {
        all_rational = false;
      }
    }
  }
  Lattice l = ValidatedLattice(name, exact && all_rational, rg, dg, file, "gram");
  if (j.contains("aliases")) {
    const json& a = j.at("aliases");
    std::vector<std::string> aliases;
    if (!a.is_array())
      throw DataFileError(file, "aliases", "expected an array of strings, got " + Dump(a));
    for (const json& alias : a) {
      if (!alias.is_string()) {
        throw DataFileError(file, "aliases", "expected an array of strings, got " + Dump(a));
      }
      aliases.push_back(alias.get<std::string>());
    }
    l.set_aliases(std::move(aliases));
  }
  l.set_construction(OptionalStringField(j, "construction", "", file));
  // Stored values must agree with what the Gram matrix implies.
  if (j.contains("det")) {
    const auto q = ExactField(j.at("det"));
    if (q && l.exact_det() && *q != *l.exact_det()) {
      throw DataFileError(
          file, "det",
          "stored " + q->ToString() + " but the Gram matrix has " + l.exact_det()->ToString());
    }
    CheckClose(NumberField(j.at("det"), "det", file), l.det(), 1e-9, file, "det");
  }
  if (j.contains("min_norm")) {
    const double mn = NumberField(j.at("min_norm"), "min_norm", file);
    if (!(mn > 0))
      throw DataFileError(file, "min_norm", "must be positive, got " + Dump(j.at("min_norm")));
    // Bounds that cost O(n^2), not an enumeration: a basis vector is a
    // lattice vector, so the minimum is at most the smallest diagonal entry
    // of the Gram matrix; and it is at least the smallest squared
    // Gram-Schmidt length, the squared diagonal of the Cholesky basis
    // (Micciancio & Goldwasser 2002, Thm. 1.1). lattice-check recomputes it.
    double upper = std::numeric_limits<double>::infinity(), lower = upper;
    for (int i = 0; i < n; ++i) {
      upper = std::min(upper, l.gram()(i, i));
      lower = std::min(lower, l.basis()(i, i) * l.basis()(i, i));
    }
    if (mn > upper * (1 + 1e-9) || mn < lower * (1 - 1e-9)) {
      std::ostringstream os;
      os.precision(17);
      os << "stored " << mn << ", but a shortest vector's norm lies in [" << lower << ", " << upper
         << "] (the Gram-Schmidt lengths and the Gram diagonal of this basis)";
      throw DataFileError(file, "min_norm", os.str());
    }
    l.set_min_norm(mn, ExactField(j.at("min_norm")));
  }
  if (j.contains("covering_radius_squared")) {
    CoveringRadius rho;
    rho.squared = NumberField(j.at("covering_radius_squared"), "covering_radius_squared", file);
    if (!(rho.squared > 0)) {
      throw DataFileError(file, "covering_radius_squared",
                          "must be positive, got " + Dump(j.at("covering_radius_squared")));
    }
    rho.squared_exact = ExactField(j.at("covering_radius_squared"));
    rho.certificate = CertificateFromString(StringField(j, "certificate", file), file);
    rho.source = OptionalStringField(j, "source", "", file);
    if (j.contains("deep_hole_coefficients")) {
      const json& d = j.at("deep_hole_coefficients");
      if (!d.is_array() || static_cast<int>(d.size()) != n) {
        throw DataFileError(file, "deep_hole_coefficients",
                            "expected " + std::to_string(n) + " numbers");
      }
      Eigen::VectorXd c(n);
      for (int i = 0; i < n; ++i) c(i) = NumberField(d[i], "deep_hole_coefficients", file);
      rho.deep_hole = l.basis() * c;
      // The deep hole's distance to the origin is the covering radius only if
      // the origin is a nearest lattice point; that is checked by
      // lattice-check with a decoder. Here: the stored norm must match.
      CheckClose(rho.deep_hole.squaredNorm(), rho.squared, 1e-9, file, "deep_hole_coefficients");
    }
    l.set_covering_radius(rho);
    // No lattice covers thinner than 1 (its balls' volume per cell is at
    // least the cell's), so a certified radius (exact or an upper bound)
    // whose thickness is below 1 is false, whatever the file says.
    if (const auto implied = l.thickness(); implied && *implied < 1.0 - 1e-9) {
      std::ostringstream os;
      os.precision(17);
      os << "covering_radius_squared = " << rho.squared << " gives thickness " << *implied
         << " < 1, which no covering can have: the radius is wrong";
      throw DataFileError(file, "covering_radius_squared", os.str());
    }
  }
  if (j.contains("thickness")) {
    const double t = NumberField(j.at("thickness"), "thickness", file);
    const auto implied = l.thickness();
    if (!implied) {
      throw DataFileError(file, "thickness",
                          "given, but the covering radius is not certified (certificate '" +
                              OptionalStringField(j, "certificate", "none", file) + "')");
    }
    CheckClose(t, *implied, 1e-6, file, "thickness");
  }
  if (j.contains("natural_basis")) {
    const json& m = j.at("natural_basis");
    if (!m.is_array() || m.empty()) throw DataFileError(file, "natural_basis", "expected rows");
    Eigen::MatrixXd nb(m.size(), n);
    for (std::size_t r = 0; r < m.size(); ++r) {
      if (!m[r].is_array() || static_cast<int>(m[r].size()) != n) {
        throw DataFileError(file, "natural_basis",
                            "row " + std::to_string(r) + " has the wrong size");
      }
      for (int c = 0; c < n; ++c) nb(r, c) = NumberField(m[r][c], "natural_basis", file);
    }
    try {
      l.set_natural_embedding(
          FamilyFromString(OptionalStringField(j, "family", "generic", file), file), nb);
    } catch (const InvalidArgumentError& e) {
      throw DataFileError(file, "natural_basis", e.what());
    }
  }
  return l;
}

namespace {

std::string Stem(const std::string& path) {
  std::string base = path.substr(path.find_last_of('/') + 1);
  const auto dot = base.find_last_of('.');
  return dot == std::string::npos ? base : base.substr(0, dot);
}

}  // namespace

Lattice ReadLatticeFile(const std::string& path) {
  const std::string text = internal::ReadDataFile(path, internal::kMaxLatticeFileBytes);
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) throw DataFileError(path, "", "file is empty");
  if (text[first] == '{') return LatticeFromJson(text, path);
  return LatticeFromNebeSloane(text, Stem(path), path);
}

Lattice LatticeFromNebeSloane(const std::string& text, const std::string& name,
                              const std::string& file) {
  std::istringstream in(text);
  std::string line;
  int n = -1;
  bool lower = false;
  std::vector<std::string> entries;
  std::optional<std::string> covering_norm;
  bool in_gram = false;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream ls(line);
    std::string tok;
    if (!(ls >> tok)) continue;
    if (tok[0] == '%') {
      in_gram = false;
      if (tok == "%GRAM") {
        // The rest of the header line, echoed in the error so the user sees
        // what was read (trimmed and cut to keep the message one line).
        std::string rest;
        std::getline(ls, rest);
        const auto first = rest.find_first_not_of(" \t\r");
        rest = first == std::string::npos
                   ? ""
                   : rest.substr(first, rest.find_last_not_of(" \t\r") - first + 1);
        if (rest.size() > 40) rest = rest.substr(0, 40) + "...";
        std::istringstream header(rest);
        long long a = -1, b = -1;
        if (!(header >> a >> b) || a < 1 || a > 64 || (b != 0 && b != a)) {
          throw DataFileError(file, "%GRAM",
                              "line " + std::to_string(line_no) + ": got '%GRAM" +
                                  (rest.empty() ? "" : " ") + rest +
                                  "', expected '%GRAM n n' or '%GRAM n 0' with 1 <= n <= 64");
        }
        if (n != -1) throw DataFileError(file, "%GRAM", "more than one %GRAM block");
        n = static_cast<int>(a);
        lower = b == 0;
        in_gram = true;
      } else if (tok == "%COVERING_NORM") {
        std::string v;
        if (!(ls >> v)) throw DataFileError(file, "%COVERING_NORM", "missing value");
        covering_norm = v;
      }
      continue;
    }
    if (!in_gram) continue;
    do {
      entries.push_back(tok);
    } while (ls >> tok);
  }
  if (n == -1) throw DataFileError(file, "%GRAM", "missing: no '%GRAM n n' or '%GRAM n 0' line");
  const std::size_t expected =
      lower ? static_cast<std::size_t>(n) * (n + 1) / 2 : static_cast<std::size_t>(n) * n;
  if (entries.size() != expected) {
    throw DataFileError(file, "%GRAM",
                        "expected " + std::to_string(expected) + " entries for n = " +
                            std::to_string(n) + ", got " + std::to_string(entries.size()));
  }
  RationalMatrix rg(n, n);
  Eigen::MatrixXd dg(n, n);
  bool all_rational = true;
  std::size_t k = 0;
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < (lower ? r + 1 : n); ++c, ++k) {
      const std::string field = "%GRAM entry " + std::to_string(k + 1);
      const json v = entries[k];
      const double x = NumberField(v, field, file);
      const auto q = ExactField(v);
      if (!q) all_rational = false;
      dg(r, c) = x;
      if (q) rg(r, c) = *q;
      if (lower) {
        dg(c, r) = x;
        if (q) rg(c, r) = *q;
      }
    }
  }
  std::optional<Lattice> lattice = ValidatedLattice(name, all_rational, rg, dg, file, "%GRAM");
  if (covering_norm) {
    CoveringRadius rho;
    rho.squared = NumberField(json(*covering_norm), "%COVERING_NORM", file);
    if (!(rho.squared > 0))
      throw DataFileError(file, "%COVERING_NORM", "must be positive, got " + *covering_norm);
    rho.squared_exact = ExactField(json(*covering_norm));
    // A user's claim, not yet checked: lattice-check recomputes it.
    rho.certificate = RadiusCertificate::kLiterature;
    rho.source = "%COVERING_NORM in " + file;
    lattice->set_covering_radius(rho);
  }
  return *lattice;
}

std::string LatticeToNebeSloane(const Lattice& l, bool lower_triangle) {
  std::ostringstream os;
  os.precision(17);
  const int n = l.dim();
  os << "% " << l.name() << " (written by spherecover)\n";
  os << "%GRAM " << n << ' ' << (lower_triangle ? 0 : n) << '\n';
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < (lower_triangle ? r + 1 : n); ++c) {
      if (c) os << ' ';
      if (l.exact_gram()) {
        os << (*l.exact_gram())(r, c).ToString();
      } else {
        os << l.gram()(r, c);
      }
    }
    os << '\n';
  }
  if (const auto& rho = l.covering_radius()) {
    if (rho->certificate == RadiusCertificate::kComputed ||
        rho->certificate == RadiusCertificate::kLiterature) {
      os << "%COVERING_NORM ";
      if (rho->squared_exact) {
        os << rho->squared_exact->ToString();
      } else {
        os << rho->squared;
      }
      os << '\n';
    }
  }
  return os.str();
}

}  // namespace spherecover
