// Copyright 2026 The spherecover Authors.
#include "grid_runner.h"

#include <algorithm>
#include <cstdint>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "spherecover/core/thread_pool.h"

namespace spherecover::app {
namespace {

class LocalGridRunner final : public GridRunner {
 public:
  explicit LocalGridRunner(int threads) : pool_(threads) {}
  bool is_root() const override { return true; }
  int parallelism() const override { return pool_.size(); }
  std::string Describe() const override {
    return std::to_string(pool_.size()) + (pool_.size() == 1 ? " thread" : " threads");
  }

  void Run(const std::vector<std::string>& tasks, const Compute& compute,
           const OnResult& on_result) override {
    std::mutex mutex;
    std::string first_error;
    pool_.ParallelFor(static_cast<std::int64_t>(tasks.size()), [&](std::int64_t i) {
      const std::size_t k = static_cast<std::size_t>(i);
      std::string result;
      try {
        result = compute(tasks[k]);
      } catch (const std::exception& e) {
        // Keep going: the other rows are still worth checkpointing.
        std::lock_guard<std::mutex> lock(mutex);
        if (first_error.empty()) first_error = "task " + tasks[k] + ": " + e.what();
        return;
      }
      std::lock_guard<std::mutex> lock(mutex);
      on_result(k, result);
    });
    if (!first_error.empty()) throw std::runtime_error(first_error);
  }

 private:
  ThreadPool pool_;
};

GridRunnerFactory& Factory() {
  static GridRunnerFactory factory;
  return factory;
}

}  // namespace

std::unique_ptr<GridRunner> MakeLocalGridRunner(int threads) {
  return std::make_unique<LocalGridRunner>(threads);
}

std::unique_ptr<GridRunner> MakeGridRunner(int threads) {
  if (Factory()) return Factory()(threads);
  return MakeLocalGridRunner(threads);
}

void SetGridRunnerFactory(GridRunnerFactory factory) { Factory() = std::move(factory); }

}  // namespace spherecover::app
