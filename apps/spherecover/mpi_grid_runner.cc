// Copyright 2026 The spherecover Authors.
//
// The MPI grid runner of `spherecover-mpi` (grid_runner.h), a dynamic work
// queue: rank 0 owns the task list and hands out one task per request, so
// ranks that draw cheap rows (low dimensions) simply ask again, and the
// expensive rows of high dimensions do not leave ranks idle as a static
// split would. Rank 0 computes too, on its own threads.
//
// Every rank runs `threads` compute threads; only each rank's main thread
// calls MPI (MPI_THREAD_FUNNELED). A non-root rank keeps `threads`
// requests outstanding: it sends that many empty requests at the start and
// then one result per task, each of which asks for the next task; the root
// answers every request with exactly one task or one stop, so a rank is
// done after `threads` stops. Messages are byte strings: an 8-byte task
// index followed by the task, the result or the error text.
//
// Tasks are a few dozen bytes, below Open MPI's eager limit, so the root's
// sends complete at once and the root never blocks while a worker is
// blocked sending it a (possibly large) result.
//
// The main threads poll (MPI_Iprobe, then a short sleep) instead of
// blocking, because Open MPI's blocking receive spins a core that the
// compute threads of the same rank need.
#include "mpi_grid_runner.h"

#include <mpi.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <deque>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include "grid_runner.h"

namespace spherecover::app {
namespace {

enum Tag : int {
  kRequest = 1,  // worker -> root: empty, asks for a task
  kResult = 2,   // worker -> root: index + result, asks for the next task
  kError = 3,    // worker -> root: index + message, asks for the next task
  kTask = 4,     // root -> worker: index + task
  kStop = 5,     // root -> worker: no more tasks for this request
};

std::vector<char> Pack(std::uint64_t index, const std::string& text) {
  std::vector<char> buffer(sizeof(index) + text.size());
  std::memcpy(buffer.data(), &index, sizeof(index));
  if (!text.empty()) std::memcpy(buffer.data() + sizeof(index), text.data(), text.size());
  return buffer;
}

std::pair<std::uint64_t, std::string> Unpack(const std::vector<char>& buffer) {
  if (buffer.size() < sizeof(std::uint64_t)) throw std::runtime_error("MPI: short message");
  std::uint64_t index = 0;
  std::memcpy(&index, buffer.data(), sizeof(index));
  return {index, std::string(buffer.data() + sizeof(index), buffer.size() - sizeof(index))};
}

void Send(const std::vector<char>& buffer, int dest, int tag) {
  MPI_Send(buffer.data(), static_cast<int>(buffer.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD);
}

// Receives a message if one is waiting; the status says who sent what.
std::optional<std::vector<char>> TryReceive(int source, MPI_Status* status) {
  int flag = 0;
  MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, status);
  if (!flag) return std::nullopt;
  int count = 0;
  MPI_Get_count(status, MPI_BYTE, &count);
  std::vector<char> buffer(static_cast<std::size_t>(count));
  MPI_Recv(buffer.data(), count, MPI_BYTE, status->MPI_SOURCE, status->MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return buffer;
}

void Idle() { std::this_thread::sleep_for(std::chrono::microseconds(200)); }

class MpiGridRunner final : public GridRunner {
 public:
  MpiGridRunner(int threads, int rank, int size)
      : threads_(threads <= 0 ? 1 : threads), rank_(rank), size_(size) {}

  bool is_root() const override { return rank_ == 0; }
  int parallelism() const override { return threads_ * size_; }
  std::string Describe() const override {
    return std::to_string(size_) + " MPI rank" + (size_ == 1 ? "" : "s") + " x " +
           std::to_string(threads_) + " thread" + (threads_ == 1 ? "" : "s");
  }

  void Run(const std::vector<std::string>& tasks, const Compute& compute,
           const OnResult& on_result) override {
    if (rank_ == 0) {
      RunRoot(tasks, compute, on_result);
    } else {
      RunWorker(compute);
    }
  }

 private:
  void RunRoot(const std::vector<std::string>& tasks, const Compute& compute,
               const OnResult& on_result) {
    std::mutex mutex;  // guards next, the delivery of results and first_error
    std::size_t next = 0;
    std::string first_error;
    auto record_error = [&](std::size_t i, const std::string& what) {
      if (first_error.empty()) first_error = "task " + tasks[i] + ": " + what;
    };
    // Rank 0's own compute threads take tasks from the same queue.
    std::vector<std::thread> local;
    for (int t = 0; t < threads_; ++t) {
      local.emplace_back([&]() {
        for (;;) {
          std::size_t i;
          {
            std::lock_guard<std::mutex> lock(mutex);
            if (next >= tasks.size()) return;
            i = next++;
          }
          std::string result;
          try {
            result = compute(tasks[i]);
          } catch (const std::exception& e) {
            std::lock_guard<std::mutex> lock(mutex);
            record_error(i, e.what());
            continue;
          }
          std::lock_guard<std::mutex> lock(mutex);
          on_result(i, result);
        }
      });
    }
    // Serve the other ranks until each has received its stops.
    int stops_left = (size_ - 1) * threads_;
    while (stops_left > 0) {
      MPI_Status status;
      std::optional<std::vector<char>> message = TryReceive(MPI_ANY_SOURCE, &status);
      if (!message) {
        Idle();
        continue;
      }
      const int source = status.MPI_SOURCE;
      std::lock_guard<std::mutex> lock(mutex);
      if (status.MPI_TAG == kResult || status.MPI_TAG == kError) {
        auto [i, text] = Unpack(*message);
        if (i >= tasks.size()) throw std::runtime_error("MPI: result for an unknown task");
        if (status.MPI_TAG == kResult) {
          on_result(static_cast<std::size_t>(i), text);
        } else {
          record_error(static_cast<std::size_t>(i),
                       "(rank " + std::to_string(source) + ") " + text);
        }
      }
      if (next < tasks.size()) {
        const std::size_t i = next++;
        Send(Pack(i, tasks[i]), source, kTask);
      } else {
        Send({}, source, kStop);
        --stops_left;
      }
    }
    for (std::thread& t : local) t.join();
    if (!first_error.empty()) throw std::runtime_error(first_error);
  }

  void RunWorker(const Compute& compute) {
    struct Outgoing {
      int tag;
      std::vector<char> buffer;
    };
    std::mutex mutex;
    std::condition_variable wake;
    std::deque<std::pair<std::uint64_t, std::string>> inbox;
    std::deque<Outgoing> outbox;
    bool closing = false;
    std::vector<std::thread> local;
    for (int t = 0; t < threads_; ++t) {
      local.emplace_back([&]() {
        for (;;) {
          std::pair<std::uint64_t, std::string> task;
          {
            std::unique_lock<std::mutex> lock(mutex);
            wake.wait(lock, [&] { return closing || !inbox.empty(); });
            if (inbox.empty()) return;
            task = std::move(inbox.front());
            inbox.pop_front();
          }
          Outgoing out;
          try {
            out = {kResult, Pack(task.first, compute(task.second))};
          } catch (const std::exception& e) {
            out = {kError, Pack(task.first, e.what())};
          }
          std::lock_guard<std::mutex> lock(mutex);
          outbox.push_back(std::move(out));
        }
      });
    }
    for (int t = 0; t < threads_; ++t) Send({}, 0, kRequest);
    int stops = 0;
    while (stops < threads_) {
      bool busy = false;
      {
        std::deque<Outgoing> sending;
        {
          std::lock_guard<std::mutex> lock(mutex);
          sending.swap(outbox);
        }
        for (const Outgoing& out : sending) Send(out.buffer, 0, out.tag);
        busy = !sending.empty();
      }
      MPI_Status status;
      if (std::optional<std::vector<char>> message = TryReceive(0, &status)) {
        busy = true;
        if (status.MPI_TAG == kStop) {
          ++stops;
        } else {
          std::lock_guard<std::mutex> lock(mutex);
          inbox.push_back(Unpack(*message));
          wake.notify_one();
        }
      }
      if (!busy) Idle();
    }
    // Every request has been answered with a stop, so nothing is in flight.
    {
      std::lock_guard<std::mutex> lock(mutex);
      closing = true;
    }
    wake.notify_all();
    for (std::thread& t : local) t.join();
  }

  int threads_;
  int rank_;
  int size_;
};

}  // namespace

std::unique_ptr<GridRunner> MakeMpiGridRunner(int threads) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return std::make_unique<MpiGridRunner>(threads, rank, size);
}

}  // namespace spherecover::app
