// Copyright 2026 The spherecover Authors.
// Atomic output files and argument validators shared by the subcommands.

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <system_error>
#include <vector>

#include "commands.h"
#include "spherecover/core/atomic_file.h"
#include "spherecover/core/data_dir.h"
#include "spherecover/core/error.h"

namespace spherecover::app {
namespace {

namespace fs = std::filesystem;

std::string Quote(const std::string& s) { return "'" + s + "'"; }

fs::path DirectoryOf(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

void CheckWritablePath(const std::string& path, const std::string& flag) {
  if (path.empty()) throw InvalidArgumentError(flag + ": '' is not a file name");
  if (path == kStandardStream) return;  // standard output
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    throw InvalidArgumentError(flag + ": " + Quote(path) + " is a directory, not a file");
  }
  if (!fs::is_directory(DirectoryOf(path), ec)) {
    throw InvalidArgumentError(flag + ": the directory " + Quote(DirectoryOf(path).string()) +
                               " of " + Quote(path) + " does not exist");
  }
  // Only regular files are written (by rename, which would put a file where
  // a FIFO or device node was: as root, --out /dev/null --force would
  // replace /dev/null) or compared (opening a FIFO to read it blocks).
  const fs::file_status st = fs::status(path, ec);
  if (fs::exists(st) && !fs::is_regular_file(st)) {
    throw InvalidArgumentError(flag + ": " + Quote(path) +
                               " exists and is not a regular file (a FIFO, device or socket); "
                               "spherecover writes only regular files");
  }
}

// Whether the regular file at `path` holds exactly `text`: sizes first, then
// block by block, so that a large file that differs is not read whole.
bool SameContents(const std::string& path, const std::string& text) {
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec || size != text.size()) return false;
  std::ifstream in(path, std::ios::binary);
  std::array<char, 1 << 16> block;
  std::size_t pos = 0;
  while (in && pos < text.size()) {
    in.read(block.data(), static_cast<std::streamsize>(block.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    if (got == 0 || text.compare(pos, got, block.data(), got) != 0) return false;
    pos += got;
  }
  return pos == text.size();
}

[[noreturn]] void CannotWrite(const std::string& flag, const std::string& path, int err) {
  throw InvalidArgumentError(flag + ": cannot write " + Quote(path) + ": " + std::strerror(err));
}

}  // namespace

std::string InputPath(const std::string& argument) {
  return argument == kStandardStream ? std::string("/dev/stdin") : argument;
}

std::string Fixed(double x, int digits) {
  std::ostringstream os;
  os << std::setprecision(digits) << x;
  return os.str();
}

void CheckOutputFile(const std::string& path, bool force, bool allow_existing,
                     const std::string& flag) {
  CheckWritablePath(path, flag);
  if (path == kStandardStream) return;
  std::error_code ec;
  if (!force && !allow_existing && fs::exists(path, ec)) {
    throw InvalidArgumentError(flag + ": " + Quote(path) + " exists; pass --force to replace it");
  }
}

void CheckOutputDirectory(const std::string& dir, const std::vector<std::string>& names, bool force,
                          const std::string& flag) {
  if (dir.empty()) throw InvalidArgumentError(flag + ": '' is not a directory name");
  if (dir == kStandardStream) {
    throw InvalidArgumentError(flag +
                               ": '-' (standard output) cannot hold a directory of files; "
                               "give a directory name (./- for one named '-')");
  }
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw InvalidArgumentError(flag + ": " + Quote(dir) + " exists and is not a directory");
  }
  if (force) return;
  for (const std::string& name : names) {
    const std::string path = (fs::path(dir) / name).string();
    if (fs::exists(path, ec)) {
      throw InvalidArgumentError(flag + ": " + Quote(path) + " exists; pass --force to replace it");
    }
  }
}

bool WriteFileSafely(const std::string& path, const std::string& text, bool force,
                     const std::string& flag) {
  CheckWritablePath(path, flag);
  if (path == kStandardStream) {
    std::cout << text << std::flush;
    return true;
  }
  std::error_code ec;
  const bool existed = fs::exists(path, ec);
  if (existed) {
    if (SameContents(path, text)) return false;
    if (!force) {
      throw InvalidArgumentError(flag + ": " + Quote(path) +
                                 " exists and differs; pass --force to replace it");
    }
  }
  // Replacing needs force (an existing file that differs was refused above);
  // without it the write fails, leaving the file alone, if another process
  // created `path` since the check.
  try {
    if (WriteFileAtomically(path, text, /*replace=*/force) == AtomicWriteResult::kExists) {
      throw InvalidArgumentError(
          flag + ": " + Quote(path) +
          " was created by another process meanwhile; pass --force to replace it");
    }
  } catch (const std::system_error& e) {
    CannotWrite(flag, path, e.code().value());
  }
  return true;
}

CLI::Validator UnsignedInteger() {
  return CLI::Validator(
      [](std::string& s) {
        const bool digits = !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
        if (!digits) return "must be a non-negative integer, got '" + s + "'";
        errno = 0;
        std::strtoull(s.c_str(), nullptr, 10);
        if (errno == ERANGE) return "must fit in 64 bits, got '" + s + "'";
        return std::string();
      },
      "UINT");
}

namespace {
CLI::Validator FiniteNumber(bool allow_zero) {
  return CLI::Validator(
      [allow_zero](std::string& s) {
        char* end = nullptr;
        const double x = s.empty() ? 0.0 : std::strtod(s.c_str(), &end);
        const std::string rule = allow_zero ? "a finite number >= 0" : "a finite number > 0";
        if (s.empty() || end != s.c_str() + s.size())
          return "must be " + rule + ", got '" + s + "'";
        if (!std::isfinite(x) || x < 0 || (!allow_zero && x == 0))
          return "must be " + rule + ", got '" + s + "'";
        // A subnormal value has lost its precision (and 1/x overflows).
        if (x != 0 && !std::isnormal(x))
          return "must be " + rule + " of at least 2.2e-308, got '" + s + "'";
        return std::string();
      },
      allow_zero ? "NONNEGATIVE" : "POSITIVE");
}
}  // namespace

CLI::Validator FinitePositive() { return FiniteNumber(false); }
CLI::Validator FiniteNonNegative() { return FiniteNumber(true); }

bool RunPlotScript(const std::string& who, const std::string& script,
                   const std::vector<std::string>& args) {
  const std::string path = DataDirectory() + "/plots/" + script;
  std::error_code ec;
  const bool debian = fs::exists("/usr/bin/python3", ec);
  std::vector<std::string> argv_s = {debian ? "/usr/bin/python3" : "python3", path};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::string shown;
  for (const std::string& a : argv_s) shown += (shown.empty() ? "" : " ") + Quote(a);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  // The script's stdout onto stderr (dup2 of 2 onto 1 in the child).
  posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO);
  pid_t pid = 0;
  const int err = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), ::environ);
  posix_spawn_file_actions_destroy(&actions);
  int status = 0;
  if (err != 0) {
    std::cerr << who << ": drawing the figures failed (" << shown << "): " << std::strerror(err)
              << "\n";
    return false;
  }
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) break;
  }
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!ok) std::cerr << who << ": drawing the figures failed (" << shown << ")\n";
  return ok;
}

int FlushStandardOutput(int code) {
  errno = 0;
  std::cout.flush();
  const bool failed = !std::cout || std::fflush(stdout) != 0 || std::ferror(stdout);
  if (!failed) return code;
  const int err = errno;
  std::cerr << "spherecover: cannot write standard output"
            << (err != 0 ? std::string(": ") + std::strerror(err) : std::string()) << "\n";
  return code != 0 ? code : kExitFailure;
}

void RefuseIfTooLong(double seconds, double limit, const std::string& what,
                     const std::string& advice) {
  if (!(seconds > limit)) return;
  std::ostringstream os;
  os.precision(2);
  os << what << " would take about " << seconds << " s (estimate; the limit is " << limit
     << " s): " << advice;
  throw InvalidArgumentError(os.str());
}

}  // namespace spherecover::app
