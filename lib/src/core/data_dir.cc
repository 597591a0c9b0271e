// Copyright 2026 The spherecover Authors.
#include "spherecover/core/data_dir.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "spherecover/core/error.h"

namespace spherecover {

std::string DataDirectory() {
  namespace fs = std::filesystem;
  std::string tried;
  if (const char* env = std::getenv("SPHERECOVER_DATA_DIR"); env && *env) {
    if (fs::is_directory(env)) return env;
    throw DataFileError(env, "SPHERECOVER_DATA_DIR", "is set but is not a directory");
  }
  std::vector<std::string> candidates;
  // The install prefix of the library actually loaded: <prefix>/lib/
  // libspherecover_core.so -> <prefix>/share/spherecover. This follows a
  // relocated install (cmake --install --prefix P) that the configured
  // prefix below would miss.
  Dl_info info;
  if (dladdr(reinterpret_cast<void*>(&DataDirectory), &info) != 0 && info.dli_fname != nullptr) {
    std::error_code ec;
    const fs::path lib = fs::canonical(info.dli_fname, ec);
    if (!ec)
      candidates.push_back((lib.parent_path().parent_path() / "share" / "spherecover").string());
  }
  candidates.push_back(SPHERECOVER_INSTALL_DATA_DIR);
  candidates.push_back(SPHERECOVER_SOURCE_DATA_DIR);
  for (const std::string& dir : candidates) {
    if (fs::is_directory(fs::path(dir) / "lattices")) return dir;
    tried += std::string(tried.empty() ? "" : ", ") + dir;
  }
  throw DataFileError("", "data directory",
                      "not found (set SPHERECOVER_DATA_DIR; tried " + tried + ")");
}

const char* Version() { return SPHERECOVER_VERSION; }

}  // namespace spherecover
