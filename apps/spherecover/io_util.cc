// Copyright 2026 The spherecover Authors.
// Atomic output files and argument validators shared by the subcommands.
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "commands.h"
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
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    throw InvalidArgumentError(flag + ": " + Quote(path) + " is a directory, not a file");
  }
  if (!fs::is_directory(DirectoryOf(path), ec)) {
    throw InvalidArgumentError(flag + ": the directory " + Quote(DirectoryOf(path).string()) + " of " +
                               Quote(path) + " does not exist");
  }
}

// Removes ".<name>.tmp.<pid>.<random>" files of processes that are gone.
void RemoveStaleTemporaries(const fs::path& dir, const std::string& name) {
  const std::string prefix = "." + name + ".tmp.";
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string f = it->path().filename().string();
    if (f.rfind(prefix, 0) != 0) continue;
    const std::string rest = f.substr(prefix.size());
    const auto dot = rest.find('.');
    if (dot == std::string::npos || dot == 0) continue;
    const std::string pid_text = rest.substr(0, dot);
    if (pid_text.find_first_not_of("0123456789") != std::string::npos || pid_text.size() > 9) continue;
    const pid_t pid = static_cast<pid_t>(std::atol(pid_text.c_str()));
    if (pid > 0 && kill(pid, 0) != 0 && errno == ESRCH) {
      std::error_code ignored;
      fs::remove(it->path(), ignored);
    }
  }
}

std::string TemporaryName(const fs::path& dir, const std::string& name) {
  std::random_device rd;
  std::ostringstream os;
  os << "." << name << ".tmp." << getpid() << "." << std::hex << rd() << rd();
  return (dir / os.str()).string();
}

[[noreturn]] void CannotWrite(const std::string& flag, const std::string& path, int err) {
  throw InvalidArgumentError(flag + ": cannot write " + Quote(path) + ": " + std::strerror(err));
}

}  // namespace

void CheckOutputFile(const std::string& path, bool force, bool allow_existing, const std::string& flag) {
  CheckWritablePath(path, flag);
  std::error_code ec;
  if (!force && !allow_existing && fs::exists(path, ec)) {
    throw InvalidArgumentError(flag + ": " + Quote(path) + " exists; pass --force to replace it");
  }
}

void CheckOutputDirectory(const std::string& dir, const std::vector<std::string>& names, bool force,
                          const std::string& flag) {
  if (dir.empty()) throw InvalidArgumentError(flag + ": '' is not a directory name");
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

bool WriteFileSafely(const std::string& path, const std::string& text, bool force, const std::string& flag) {
  CheckWritablePath(path, flag);
  std::error_code ec;
  const bool existed = fs::exists(path, ec);
  if (existed) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream old;
    old << in.rdbuf();
    if (in && old.str() == text) return false;
    if (!force) {
      throw InvalidArgumentError(flag + ": " + Quote(path) + " exists and differs; pass --force to replace it");
    }
  }
  const fs::path dir = DirectoryOf(path);
  const std::string name = fs::path(path).filename().string();
  RemoveStaleTemporaries(dir, name);
  const std::string tmp = TemporaryName(dir, name);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) CannotWrite(flag, path, errno);
  auto fail = [&](int err) {
    ::close(fd);
    ::unlink(tmp.c_str());
    CannotWrite(flag, path, err);
  };
  for (std::size_t done = 0; done < text.size();) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(errno);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) fail(errno);
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    CannotWrite(flag, path, err);
  }
  bool placed = false;
  if (!existed) {
    // No replacement intended: link fails with EEXIST if another process
    // created the file since the check above.
    if (::link(tmp.c_str(), path.c_str()) == 0) {
      ::unlink(tmp.c_str());
      placed = true;
    } else if (errno == EEXIST && !force) {
      ::unlink(tmp.c_str());
      throw InvalidArgumentError(flag + ": " + Quote(path) +
                                 " was created by another process meanwhile; pass --force to replace it");
    }
    // Other errors (a file system without hard links): rename below.
  }
  if (!placed && ::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    CannotWrite(flag, path, err);
  }
  // The rename is durable once the directory is flushed too.
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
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
        if (s.empty() || end != s.c_str() + s.size()) return "must be " + rule + ", got '" + s + "'";
        if (!std::isfinite(x) || x < 0 || (!allow_zero && x == 0)) return "must be " + rule + ", got '" + s + "'";
        // A subnormal value has lost its precision (and 1/x overflows).
        if (x != 0 && !std::isnormal(x)) return "must be " + rule + " of at least 2.2e-308, got '" + s + "'";
        return std::string();
      },
      allow_zero ? "NONNEGATIVE" : "POSITIVE");
}
}  // namespace

CLI::Validator FinitePositive() { return FiniteNumber(false); }
CLI::Validator FiniteNonNegative() { return FiniteNumber(true); }

}  // namespace spherecover::app
