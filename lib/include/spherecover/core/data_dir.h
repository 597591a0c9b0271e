// Copyright 2026 The spherecover Authors.
/// \file
/// Where the project's data files (data/lattices, data/tables) are found.
#ifndef SPHERECOVER_CORE_DATA_DIR_H_
#define SPHERECOVER_CORE_DATA_DIR_H_

#include <string>

namespace spherecover {

/// The data directory, by lookup and never a hard-coded path:
///  1. $SPHERECOVER_DATA_DIR, if set and non-empty;
///  2. `<prefix>/share/spherecover`, where `<prefix>` is the parent of the
///     directory holding the loaded spherecover library (a relocated
///     install), if it holds lattices/;
///  3. the configured install prefix's share/spherecover;
///  4. the source tree's data/ that this build came from, if it still exists.
/// Throws DataFileError naming every place tried when none exists.
std::string DataDirectory();

/// The library's version, "MAJOR.MINOR.PATCH".
const char* Version();

}  // namespace spherecover

#endif  // SPHERECOVER_CORE_DATA_DIR_H_
