// Copyright 2026 The spherecover Authors.
#include "spherecover/cover/cover_io.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <system_error>
#include <vector>

#include "core/data_file_internal.h"
#include "core/json_internal.h"
#include "cover/certify_internal.h"
#include "spherecover/core/atomic_file.h"
#include "spherecover/core/data_dir.h"
#include "spherecover/core/error.h"

namespace spherecover {
namespace {

using internal::Field;
using internal::Number;
using internal::String;
using nlohmann::json;

json VectorToJson(const Eigen::VectorXd& v) {
  json a = json::array();
  for (int k = 0; k < v.size(); ++k) a.push_back(v[k]);
  return a;
}

// nlohmann parses NaN/Infinity literals as errors already; numbers too large
// for a double arrive as inf and are caught by Number().
Eigen::VectorXd Vector(const json& v, int dim, const std::string& field, const std::string& file) {
  if (!v.is_array())
    throw DataFileError(file, field, "expected an array, got " + internal::Shown(v));
  if (static_cast<int>(v.size()) != dim) {
    std::ostringstream os;
    os << "has " << v.size() << " entries, expected dim = " << dim;
    throw DataFileError(file, field, os.str());
  }
  Eigen::VectorXd x(dim);
  for (int k = 0; k < dim; ++k) {
    x[k] = Number(v[k], field + "[" + std::to_string(k) + "]", file);
  }
  return x;
}

CertificateKind KindFromString(const std::string& s, const std::string& file) {
  for (CertificateKind k :
       {CertificateKind::kNone, CertificateKind::kLattice, CertificateKind::kExact,
        CertificateKind::kEmpirical, CertificateKind::kShell}) {
    if (s == ToString(k)) return k;
  }
  throw DataFileError(file, "certificate.kind",
                      "'" + s + "' is not one of none, lattice, exact, empirical, shell");
}

std::uint64_t Unsigned(const json& v, const std::string& field, const std::string& file) {
  if (!v.is_number_integer() ||
      (v.is_number_integer() && !v.is_number_unsigned() && v.get<std::int64_t>() < 0)) {
    throw DataFileError(file, field, "expected a non-negative integer, got " + internal::Shown(v));
  }
  return v.get<std::uint64_t>();
}

}  // namespace

std::string CoverToJson(const BallCover& cover, const Provenance& provenance) {
  json j;
  j["format"] = kCoverFormat;
  j["dim"] = cover.ball.dim();
  j["ball_center"] = VectorToJson(cover.ball.center);
  j["radius"] = cover.ball.radius;
  j["eps"] = cover.eps;
  if (cover.ball.euclidean()) {
    j["norm"] = "euclidean";
  } else {
    json P = json::array();
    for (int r = 0; r < cover.ball.P.rows(); ++r) {
      P.push_back(VectorToJson(cover.ball.P.row(r).transpose()));
    }
    j["norm"] = json{{"P", P}};
  }
  j["method"] = cover.method;
  j["lattice"] = cover.lattice;
  j["count"] = cover.count();
  json centers = json::array();
  for (int i = 0; i < cover.count(); ++i) centers.push_back(VectorToJson(cover.centers.col(i)));
  j["centers"] = centers;
  const Certificate& c = cover.certificate;
  j["certificate"] = json{{"kind", ToString(c.kind)}, {"covered", c.covered},
                          {"max_gap", c.max_gap},     {"witness", VectorToJson(c.witness)},
                          {"samples", c.samples},     {"seed", c.seed},
                          {"method", c.method}};
  // Written only when false, so that the files of every other cover keep
  // their fields.
  if (!c.witness_attains_gap) j["certificate"]["witness_attains_gap"] = false;
  j["provenance"] =
      json{{"command", provenance.command},
           {"version", provenance.version.empty() ? std::string(Version()) : provenance.version},
           {"seed", provenance.seed}};
  return j.dump(2) + "\n";
}

BallCover CoverFromJson(const std::string& text, const std::string& file) {
  return CoverFromJson(text, file, nullptr);
}

BallCover CoverFromJson(const std::string& text, const std::string& file, Provenance* provenance) {
  const json j = internal::ParseJson(text, file);
  if (!j.is_object()) throw DataFileError(file, "", "expected a JSON object");
  const std::string format = String(Field(j, "format", file), "format", file);
  if (format != kCoverFormat && format != kRefineFormat) {
    throw DataFileError(file, "format",
                        "'" + format + "' is not supported (expected " + kCoverFormat + " or " +
                            kRefineFormat + ")");
  }
  // A refine result covers the unit ball at the origin with balls of its
  // `radius` (cover_io.h).
  const bool refine = format == kRefineFormat;
  const json& jdim = Field(j, "dim", file);
  if (!jdim.is_number_integer() || jdim.get<std::int64_t>() < 1 ||
      jdim.get<std::int64_t>() > 1000000) {
    throw DataFileError(file, "dim", "expected an integer >= 1, got " + internal::Shown(jdim));
  }
  const int dim = jdim.get<int>();

  BallCover cover;
  if (refine) {
    cover.ball.center = Eigen::VectorXd::Zero(dim);
    cover.ball.radius = 1.0;
    cover.eps = Number(Field(j, "radius", file), "radius", file);
    if (!(cover.eps > 0)) {
      throw DataFileError(file, "radius", "must be > 0, got " + internal::Shown(j.at("radius")));
    }
    for (const char* f : {"ball_center", "eps", "norm"}) {
      if (j.contains(f)) {
        throw DataFileError(file, f,
                            std::string("is not a field of ") + kRefineFormat +
                                " (the unit ball at the origin, covered at `radius`)");
      }
    }
  } else {
    cover.ball.center = Vector(Field(j, "ball_center", file), dim, "ball_center", file);
    cover.ball.radius = Number(Field(j, "radius", file), "radius", file);
    if (!(cover.ball.radius > 0)) {
      throw DataFileError(file, "radius", "must be > 0, got " + internal::Shown(j.at("radius")));
    }
    cover.eps = Number(Field(j, "eps", file), "eps", file);
    if (!(cover.eps > 0))
      throw DataFileError(file, "eps", "must be > 0, got " + internal::Shown(j.at("eps")));
  }

  if (j.contains("norm")) {
    const json& norm = j.at("norm");
    if (norm.is_string()) {
      if (norm.get<std::string>() != "euclidean") {
        throw DataFileError(
            file, "norm",
            "expected \"euclidean\" or {\"P\": matrix}, got " + internal::Shown(norm));
      }
    } else if (norm.is_object()) {
      if (!norm.contains("P")) throw DataFileError(file, "norm.P", "missing");
      const json& P = norm.at("P");
      if (!P.is_array() || static_cast<int>(P.size()) != dim) {
        throw DataFileError(file, "norm.P",
                            "expected a dim x dim array (dim = " + std::to_string(dim) + ")");
      }
      // Every row is checked before the dim x dim matrix is allocated, so
      // that a short file cannot ask for dim^2 doubles ([[], [], ...]).
      std::vector<Eigen::VectorXd> rows;
      rows.reserve(dim);
      for (int r = 0; r < dim; ++r) {
        rows.push_back(Vector(P[r], dim, "norm.P[" + std::to_string(r) + "]", file));
      }
      cover.ball.P.resize(dim, dim);
      for (int r = 0; r < dim; ++r) cover.ball.P.row(r) = rows[r].transpose();
      try {
        cover.ball.Validate();
      } catch (const InvalidArgumentError& e) {
        throw DataFileError(file, "norm.P",
                            std::string("not symmetric positive definite (") + e.what() + ")");
      }
      try {
        internal::MetricAllowance(cover.ball);
      } catch (const InvalidArgumentError& e) {
        throw DataFileError(file, "norm.P", e.what());
      }
    } else {
      throw DataFileError(
          file, "norm", "expected \"euclidean\" or {\"P\": matrix}, got " + internal::Shown(norm));
    }
  }

  cover.method = j.contains("method") ? String(j.at("method"), "method", file) : "file";
  cover.lattice = j.contains("lattice") ? String(j.at("lattice"), "lattice", file) : "";

  const json& centers = Field(j, "centers", file);
  if (!centers.is_array()) {
    throw DataFileError(file, "centers",
                        "expected an array of arrays, got " + internal::Shown(centers));
  }
  if (centers.empty()) throw DataFileError(file, "centers", "is empty");
  const int n = static_cast<int>(centers.size());
  // As for P: every centre is checked before the dim x n matrix is allocated.
  std::vector<Eigen::VectorXd> columns;
  columns.reserve(n);
  for (int i = 0; i < n; ++i) {
    columns.push_back(Vector(centers[i], dim, "centers[" + std::to_string(i) + "]", file));
  }
  cover.centers.resize(dim, n);
  for (int i = 0; i < n; ++i) cover.centers.col(i) = columns[i];
  if (j.contains("count")) {
    const json& count = j.at("count");
    if (!count.is_number_integer() || count.get<std::int64_t>() != n) {
      throw DataFileError(
          file, "count",
          "is " + internal::Shown(count) + " but centers has " + std::to_string(n) + " entries");
    }
  }

  if (j.contains("certificate")) {
    const json& c = j.at("certificate");
    if (!c.is_object()) {
      throw DataFileError(file, "certificate", "expected an object, got " + internal::Shown(c));
    }
    Certificate& cert = cover.certificate;
    if (c.contains("kind")) {
      cert.kind = KindFromString(String(c.at("kind"), "certificate.kind", file), file);
    }
    if (c.contains("covered")) {
      if (!c.at("covered").is_boolean()) {
        throw DataFileError(file, "certificate.covered",
                            "expected true or false, got " + internal::Shown(c.at("covered")));
      }
      cert.covered = c.at("covered").get<bool>();
    }
    if (c.contains("max_gap")) {
      cert.max_gap = Number(c.at("max_gap"), "certificate.max_gap", file);
      if (cert.max_gap < 0) {
        throw DataFileError(file, "certificate.max_gap", "must be >= 0");
      }
    }
    if (c.contains("witness") && !(c.at("witness").is_array() && c.at("witness").empty())) {
      cert.witness = Vector(c.at("witness"), dim, "certificate.witness", file);
    }
    if (c.contains("witness_attains_gap")) {
      if (!c.at("witness_attains_gap").is_boolean()) {
        throw DataFileError(
            file, "certificate.witness_attains_gap",
            "expected true or false, got " + internal::Shown(c.at("witness_attains_gap")));
      }
      cert.witness_attains_gap = c.at("witness_attains_gap").get<bool>();
    }
    if (c.contains("samples")) {
      cert.samples =
          static_cast<std::int64_t>(Unsigned(c.at("samples"), "certificate.samples", file));
    }
    if (c.contains("seed")) cert.seed = Unsigned(c.at("seed"), "certificate.seed", file);
    if (c.contains("method")) cert.method = String(c.at("method"), "certificate.method", file);
  }

  if (provenance != nullptr) {
    *provenance = Provenance{};
    if (j.contains("provenance")) {
      const json& p = j.at("provenance");
      if (!p.is_object()) {
        throw DataFileError(file, "provenance", "expected an object, got " + internal::Shown(p));
      }
      if (p.contains("command")) {
        provenance->command = String(p.at("command"), "provenance.command", file);
      }
      if (p.contains("version")) {
        provenance->version = String(p.at("version"), "provenance.version", file);
      }
      if (p.contains("seed")) provenance->seed = Unsigned(p.at("seed"), "provenance.seed", file);
    }
  }
  return cover;
}

BallCover ReadCoverFile(const std::string& path, Provenance* provenance) {
  return CoverFromJson(internal::ReadDataFile(path, internal::kMaxCoverFileBytes), path,
                       provenance);
}

void WriteCoverFile(const std::string& path, const BallCover& cover, const Provenance& provenance) {
  const std::string text = CoverToJson(cover, provenance);
  if (path.empty()) throw DataFileError(path, "", "cannot write: the file name is empty");
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw DataFileError(path, "", "cannot write: it is a directory");
  try {
    WriteFileAtomically(path, text, /*replace=*/true);
  } catch (const std::system_error& e) {
    throw DataFileError(path, "", std::string("cannot write: ") + e.what());
  }
}

}  // namespace spherecover
