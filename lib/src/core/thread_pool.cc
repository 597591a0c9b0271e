// Copyright 2026 The spherecover Authors.
#include "spherecover/core/thread_pool.h"

#include <exception>
#include <string>
#include <system_error>

namespace spherecover {

ThreadPool::ThreadPool(int threads) {
  size_ = threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency());
  if (size_ < 1) size_ = 1;
  // The calling thread is one of the size_ workers.
  try {
    workers_.reserve(static_cast<std::size_t>(size_ - 1));
    for (int i = 1; i < size_; ++i) workers_.emplace_back([this] { Work(); });
  } catch (const std::system_error& e) {
    // Out of threads or memory part-way (a thread limit, an address-space
    // limit): the destructor does not run for a constructor that throws, so
    // the started workers are stopped and joined here. Leaving them
    // joinable would end the process in std::terminate.
    const std::size_t started = workers_.size();
    StopAndJoin();
    throw std::system_error(e.code(), "cannot start thread " + std::to_string(started + 2) +
                                          " of " + std::to_string(size_) + " (use fewer threads)");
  }
}

void ThreadPool::StopAndJoin() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (auto& t : workers_) t.join();
  workers_.clear();
}

ThreadPool::~ThreadPool() { StopAndJoin(); }

void ThreadPool::RunShare() {
  // Called with mutex_ held; releases it while running a body.
  std::unique_lock<std::mutex> lock(mutex_, std::adopt_lock);
  while (next_ < count_) {
    const std::int64_t i = next_++;
    ++busy_;
    lock.unlock();
    std::exception_ptr err;
    try {
      (*body_)(i);
    } catch (...) {
      err = std::current_exception();
    }
    lock.lock();
    --busy_;
    if (err && !error_) error_ = err;
    if (error_) next_ = count_;  // stop handing out work after a failure
  }
  if (busy_ == 0) done_.notify_all();
  lock.release();
}

void ThreadPool::Work() {
  std::uint64_t seen = 0;
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
    if (stop_) return;
    seen = generation_;
    lock.release();  // RunShare adopts the held mutex and hands it back held
    RunShare();
    lock = std::unique_lock<std::mutex>(mutex_, std::adopt_lock);
  }
}

void ThreadPool::ParallelFor(std::int64_t count, const std::function<void(std::int64_t)>& body) {
  if (count <= 0) return;
  std::lock_guard<std::mutex> call(call_mutex_);
  if (size_ == 1) {
    for (std::int64_t i = 0; i < count; ++i) body(i);
    return;
  }
  std::unique_lock<std::mutex> lock(mutex_);
  body_ = &body;
  count_ = count;
  next_ = 0;
  error_ = nullptr;
  ++generation_;
  wake_.notify_all();
  lock.release();
  RunShare();
  lock = std::unique_lock<std::mutex>(mutex_, std::adopt_lock);
  done_.wait(lock, [&] { return next_ >= count_ && busy_ == 0; });
  body_ = nullptr;
  std::exception_ptr err = error_;
  error_ = nullptr;
  lock.unlock();
  if (err) std::rethrow_exception(err);
}

}  // namespace spherecover
