// Copyright 2026 The spherecover Authors.
#include "spherecover/core/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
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
    if (pid_text.find_first_not_of("0123456789") != std::string::npos || pid_text.size() > 9)
      continue;
    const pid_t pid = static_cast<pid_t>(std::atol(pid_text.c_str()));
    if (pid > 0 && kill(pid, 0) != 0 && errno == ESRCH) {
      std::error_code ignored;
      fs::remove(it->path(), ignored);
    }
  }
}

// The temporary files being written, for the signal handler to remove. A
// signal handler may only use async-signal-safe calls, so the registry is a
// fixed array of paths with an atomic state per slot (no allocation, no
// lock): 0 free, 1 being filled or emptied, 2 holds a path to remove.
constexpr int kSlots = 64;
constexpr std::size_t kMaxPath = 4096;
std::atomic<int> g_slot_state[kSlots];
char g_slot_path[kSlots][kMaxPath];

// The signals that end a process by default and can interrupt a write: a
// user's Ctrl-C (SIGINT), kill's default (SIGTERM), a closed terminal
// (SIGHUP) and a file-size limit reached mid-write (SIGXFSZ).
constexpr int kCleanupSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGXFSZ};

extern "C" void RemoveTemporariesAndReraise(int sig) {
  const int saved = errno;
  for (int i = 0; i < kSlots; ++i) {
    if (g_slot_state[i].load(std::memory_order_acquire) == 2) ::unlink(g_slot_path[i]);
  }
  // Die of the same signal, so that the parent sees what it sent.
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  ::sigaction(sig, &dfl, nullptr);
  errno = saved;
  ::raise(sig);
}

// Installs the handler for each signal whose disposition is still the
// default (termination), once per process. A handler the program installed
// itself (Python's SIGINT, a controller's SIGTERM) is left alone, and so is
// an ignored signal: the handler only acts where the process would have
// died anyway.
void InstallCleanupHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int sig : kCleanupSignals) {
      struct sigaction old {};
      if (::sigaction(sig, nullptr, &old) != 0) continue;
      if ((old.sa_flags & SA_SIGINFO) != 0 || old.sa_handler != SIG_DFL) continue;
      struct sigaction act {};
      act.sa_handler = RemoveTemporariesAndReraise;
      sigemptyset(&act.sa_mask);
      for (int other : kCleanupSignals) sigaddset(&act.sa_mask, other);
      act.sa_flags = SA_RESTART;
      ::sigaction(sig, &act, nullptr);
    }
  });
}

// Holds tmp in the registry while it exists; a full registry (more than
// kSlots writes at once) or a longer path only loses the cleanup on a
// signal, which the stale-file removal of the next write still covers.
class RegisteredTemporary {
 public:
  explicit RegisteredTemporary(const std::string& tmp) {
    if (tmp.size() >= kMaxPath) return;
    for (int i = 0; i < kSlots; ++i) {
      int expected = 0;
      if (g_slot_state[i].compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) {
        std::memcpy(g_slot_path[i], tmp.c_str(), tmp.size() + 1);
        g_slot_state[i].store(2, std::memory_order_release);
        slot_ = i;
        return;
      }
    }
  }
  // Called once the temporary is renamed, linked or unlinked.
  ~RegisteredTemporary() {
    if (slot_ < 0) return;
    g_slot_state[slot_].store(1, std::memory_order_release);
    g_slot_path[slot_][0] = '\0';
    g_slot_state[slot_].store(0, std::memory_order_release);
  }
  RegisteredTemporary(const RegisteredTemporary&) = delete;
  RegisteredTemporary& operator=(const RegisteredTemporary&) = delete;

 private:
  int slot_ = -1;
};

std::string TemporaryName(const fs::path& dir, const std::string& name) {
  std::random_device rd;
  std::ostringstream os;
  os << "." << name << ".tmp." << getpid() << "." << std::hex << rd() << rd();
  return (dir / os.str()).string();
}

}  // namespace

AtomicWriteResult WriteFileAtomically(const std::string& path, std::string_view text,
                                      bool replace) {
  const fs::path dir = DirectoryOf(path);
  const std::string name = fs::path(path).filename().string();
  RemoveStaleTemporaries(dir, name);
  const std::string tmp = TemporaryName(dir, name);
  InstallCleanupHandlers();
  // Registered before the file exists, so that no signal finds it unlisted;
  // unlinking a name that does not exist yet is harmless.
  const RegisteredTemporary registered(tmp);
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
