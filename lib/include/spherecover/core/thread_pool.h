// Copyright 2026 The spherecover Authors.
/// \file
/// A fixed pool of worker threads for data-parallel loops.
///
/// The controller solves the N nominal policies of a horizon at once
/// (docs/mpc.md, "The controller"); the threads are created once and reused
/// every horizon, so a horizon pays no thread start-up cost.
#ifndef SPHERECOVER_CORE_THREAD_POOL_H_
#define SPHERECOVER_CORE_THREAD_POOL_H_

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace spherecover {

/// A fixed set of worker threads that runs data-parallel loops (ParallelFor).
///
/// The workers are started in the constructor and joined in the destructor;
/// the pool owns them and is neither copyable nor movable. ParallelFor may be
/// called from any thread (calls are serialised); size() is constant.
class ThreadPool {
 public:
  /// threads <= 0 means std::thread::hardware_concurrency(). With one thread
  /// the calling thread does all the work and no worker is started.
  /// Throws std::system_error (with the errno of the failed start, and the
  /// number of the thread that could not start) when the system refuses a
  /// thread; the workers already started are stopped and joined first.
  explicit ThreadPool(int threads = 0);
  /// Stops and joins the workers; must not race with a ParallelFor call.
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  /// Number of threads taking part in a loop, the calling thread included
  /// (>= 1).
  int size() const { return size_; }

  /// Calls body(i) for i in [0, count), spread over the pool and the calling
  /// thread, and returns when all calls have finished. The first exception
  /// thrown by a call is rethrown here after the loop ends. Calls to
  /// ParallelFor from several threads at once are serialised.
  void ParallelFor(std::int64_t count, const std::function<void(std::int64_t)>& body);

 private:
  void Work();
  void RunShare();
  void StopAndJoin();

  int size_ = 1;
  std::vector<std::thread> workers_;
  std::mutex call_mutex_;  ///< one ParallelFor at a time
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  const std::function<void(std::int64_t)>* body_ = nullptr;
  std::int64_t count_ = 0;
  std::int64_t next_ = 0;
  int busy_ = 0;
  std::uint64_t generation_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace spherecover

#endif  // SPHERECOVER_CORE_THREAD_POOL_H_
