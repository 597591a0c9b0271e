// Copyright 2026 The spherecover Authors.
#include "spherecover/core/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <sstream>
#include <system_error>

namespace spherecover {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void Fail(int err, const std::string& what) {
  throw std::system_error(err, std::generic_category(), what);
}

fs::path DirectoryOf(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? fs::path(".") : parent;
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

}  // namespace

AtomicWriteResult WriteFileAtomically(const std::string& path, std::string_view text, bool replace) {
  const fs::path dir = DirectoryOf(path);
  const std::string name = fs::path(path).filename().string();
  RemoveStaleTemporaries(dir, name);
  const std::string tmp = TemporaryName(dir, name);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) Fail(errno, "cannot create a temporary file in '" + dir.string() + "'");
  auto fail = [&](int err, const std::string& what) {
    ::close(fd);
    ::unlink(tmp.c_str());
    Fail(err, what);
  };
  for (std::size_t done = 0; done < text.size();) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(errno, "write failed");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) fail(errno, "fsync failed");
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    Fail(err, "close failed");
  }
  bool placed = false;
  if (!replace) {
    if (::link(tmp.c_str(), path.c_str()) == 0) {
      ::unlink(tmp.c_str());
      placed = true;
    } else if (errno == EEXIST) {
      ::unlink(tmp.c_str());
      return AtomicWriteResult::kExists;
    } else {
      // No hard links here (EPERM, ENOTSUP, ...): check, then rename. A
      // file created between the two is replaced; nothing better exists
      // on such a file system.
      std::error_code ec;
      if (fs::exists(path, ec)) {
        ::unlink(tmp.c_str());
        return AtomicWriteResult::kExists;
      }
    }
  }
  if (!placed && ::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    Fail(err, "rename failed");
  }
  // The rename is durable once the directory is flushed too.
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
  return AtomicWriteResult::kWritten;
}

}  // namespace spherecover
