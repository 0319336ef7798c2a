#include "riskplan/core/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace riskplan {

unsigned resolve_threads(unsigned threads) {
  return threads > 0 ? threads : std::max(1u, std::thread::hardware_concurrency());
}

namespace {

// The shared state of one loop: indices handed out in increasing order, the lowest failing index
// and its exception, the count of finished tasks (for a watcher).
class Loop {
 public:
  Loop(std::size_t n, const std::function<void(std::size_t)>& task)
      : n_(n), task_(task), lowest_failure_(n) {}

  // Runs tasks until none is left, the loop is stopped, or every index left is above a failure.
  void work() {
    for (std::size_t i = next_++; i < n_ && !stopped_; i = next_++) {
      if (i > lowest_failure_.load())
        continue;
      try {
        task_(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex_);
        if (i < lowest_failure_.load()) {
          lowest_failure_ = i;
          error_ = std::current_exception();
        }
      }
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        ++done_;
      }
      finished_.notify_all();
    }
  }

  void stop() { stopped_ = true; }

  // Waits up to `interval` for a task to finish; the tasks finished so far.
  std::size_t wait(std::chrono::duration<double> interval, std::size_t seen) {
    std::unique_lock<std::mutex> lock(mutex_);
    finished_.wait_for(lock, interval, [&] { return done_ != seen || done_ == n_; });
    return done_;
  }

  void rethrow() const {
    if (error_)
      std::rethrow_exception(error_);
  }

 private:
  std::size_t n_;
  const std::function<void(std::size_t)>& task_;
  std::atomic<std::size_t> next_{0};
  std::atomic<bool> stopped_{false};
  std::atomic<std::size_t> lowest_failure_;  // n_: none yet; indices above it do not start
  std::exception_ptr error_;
  std::mutex mutex_;
  std::condition_variable finished_;
  std::size_t done_ = 0;
};

}  // namespace

void parallel_for(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& task) {
  const std::size_t count = std::min<std::size_t>(resolve_threads(threads), n);
  if (count <= 1) {
    for (std::size_t i = 0; i < n; ++i)
      task(i);
    return;
  }
  Loop loop(n, task);
  std::vector<std::thread> pool;
  pool.reserve(count - 1);
  for (std::size_t t = 1; t < count; ++t)
    pool.emplace_back([&loop] { loop.work(); });
  loop.work();
  for (std::thread& t : pool)
    t.join();
  loop.rethrow();
}

bool parallel_for(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& task,
                  const ParallelWatch& watch) {
  if (!(watch.interval_s > 0.0))
    throw std::invalid_argument("parallel_for: the watch interval must be > 0");
  const std::size_t count =
      std::max<std::size_t>(1, std::min<std::size_t>(resolve_threads(threads), n));
  Loop loop(n, task);
  std::vector<std::thread> pool;
  pool.reserve(count);
  for (std::size_t t = 0; t < count; ++t)
    pool.emplace_back([&loop] { loop.work(); });
  bool completed = true;
  std::exception_ptr poll_error;
  const std::chrono::duration<double> interval(watch.interval_s);
  for (std::size_t seen = 0;;) {
    const std::size_t done = loop.wait(interval, seen);
    if (watch.poll) {
      try {
        if (!watch.poll(done, n))
          completed = false;
      } catch (...) {
        poll_error = std::current_exception();
        completed = false;
      }
    }
    seen = done;
    if (!completed) {
      loop.stop();
      break;
    }
    if (done == n)
      break;
  }
  for (std::thread& t : pool)
    t.join();
  loop.rethrow();
  if (poll_error)
    std::rethrow_exception(poll_error);
  return completed;
}

}  // namespace riskplan
