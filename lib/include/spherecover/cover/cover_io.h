// Copyright 2026 The spherecover Authors.
/// \file
/// Cover files: a BallCover as JSON, format "spherecover-cover/1".
///
///   {
///     "format": "spherecover-cover/1",
///     "dim": 2,
///     "ball_center": [0, 0],
///     "radius": 0.0275,
///     "eps": 0.0117,
///     "norm": "euclidean",            or {"P": [[..], ..]} (dim x dim, SPD)
///     "method": "lattice:A2*:centered",
///     "lattice": "A2*",               "" when not lattice-based
///     "count": 13,
///     "centers": [[x, y], ...],       count arrays of dim numbers
///     "certificate": {"kind": "exact", "covered": true, "max_gap": ..,
///                     "witness": [..], "samples": 0, "seed": 0, "method": ".."},
///                     (and "witness_attains_gap": false when the witness is only
///                     the deepest point known: Certificate, ball_cover.h)
///     "provenance": {"command": "spherecover cover ...", "version": "0.1.0",
///                    "seed": 1}
///   }
///
/// Required on input: format, dim, ball_center, radius, eps, centers. The
/// rest is optional, so hand-written files are accepted: norm defaults to
/// "euclidean", method to "file", lattice to "", and a missing certificate
/// is kind "none". When count is present it must equal the number of
/// centres. Numbers are written with round-trip precision.
///
/// Every validation failure throws DataFileError(file, field, reason), e.g.
/// "cover.json: field 'eps': must be > 0, got -1". Checked: the format
/// version; missing fields; types; NaN or infinite numbers; dim >= 1;
/// radius > 0; eps > 0; ball_center and every centre (and the witness) of
/// length dim; centers non-empty; count; P symmetric positive definite.
///
/// The readers also take the output of `spherecover refine --json`, format
/// "spherecover-refine/1": {dim, count, radius, centers, certificate, ...},
/// the smallest radius at which count balls cover the unit ball
/// (MinimalCoveringRadius, refine.h). It is read as the cover of the unit
/// ball at the origin (radius 1, Euclidean) by balls of radius eps =
/// `radius`; ball_center and eps are not in it, and the other fields are
/// checked as above.
#ifndef SPHERECOVER_COVER_COVER_IO_H_
#define SPHERECOVER_COVER_COVER_IO_H_

#include <cstdint>
#include <string>

#include "spherecover/cover/ball_cover.h"

namespace spherecover {

/// The format tag ("format" field) of the cover files this version reads
/// and writes.
inline constexpr const char* kCoverFormat = "spherecover-cover/1";
/// The format tag of `refine --json` output, which the readers take as the
/// cover of the unit ball (the file comment).
inline constexpr const char* kRefineFormat = "spherecover-refine/1";

/// Where a cover file came from (data files carry their provenance:
/// CONTRIBUTING.md, "Data and provenance").
struct Provenance {
  std::string command;     ///< the command line that produced the file
  std::string version;     ///< spherecover version; Version() when empty
  std::uint64_t seed = 0;  ///< seed of the run that made the cover (0 if none)
};

/// Pretty-printed JSON ending in a newline. Deterministic.
std::string CoverToJson(const BallCover& cover, const Provenance& provenance);

/// Parses and validates. `file` is used only in error messages. If
/// `provenance` is non-null it receives the file's provenance (empty fields
/// when absent).
///@{
BallCover CoverFromJson(const std::string& text, const std::string& file);
BallCover CoverFromJson(const std::string& text, const std::string& file, Provenance* provenance);
///@}

/// Reads and validates a cover file; DataFileError (field "") when the file
/// cannot be opened or is not JSON.
BallCover ReadCoverFile(const std::string& path, Provenance* provenance = nullptr);

/// Writes CoverToJson to path, replacing the file if it exists. The write is
/// atomic (WriteFileAtomically): an interrupted or failed call leaves the
/// old file or the whole new one, never a truncated file. DataFileError
/// (field "", with the system's reason) when the file cannot be written.
void WriteCoverFile(const std::string& path, const BallCover& cover, const Provenance& provenance);

}  // namespace spherecover

#endif  // SPHERECOVER_COVER_COVER_IO_H_
