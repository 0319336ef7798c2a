#pragma once
// Long C++ calls that Ctrl-C can stop: the work runs on a worker thread without the GIL while the
// calling (Python) thread polls for signals every 0.1 s and forwards progress to a Python
// callable. The work reports through a Tracker, whose advance() throws api::Cancelled once a
// KeyboardInterrupt (or an exception from the Python callable) arrived; the Python exception is
// then re-raised in place of Cancelled.

#include <atomic>
#include <chrono>
#include <cstddef>
#include <future>
#include <optional>
#include <thread>
#include <utility>

#include "bindings.hpp"
#include "riskplan/api/progress.hpp"

namespace riskplan::python {

/// What the work sees: progress counts and the stop request. Safe from any thread.
class Tracker {
 public:
  /// Records (done, total) of the current stage; throws api::Cancelled when a stop was requested.
  void advance(std::size_t done, std::size_t total) {
    done_ = done;
    total_ = total;
    check();
  }
  /// Throws api::Cancelled when a stop was requested.
  void check() const {
    if (stop_)
      throw api::Cancelled("cancelled");
  }
  std::atomic<std::size_t> done_{0}, total_{0};
  std::atomic<bool> stop_{false};
};

/// Runs work(tracker) on a worker thread; must be called with the GIL held. Returns its result,
/// rethrows its exception, or raises the KeyboardInterrupt / the callable's exception that
/// stopped it. `progress` (None or a callable (done, total)) is called on this thread.
template <typename Work>
auto run_interruptible(Work&& work, const py::object& progress) {
  Tracker tracker;
  auto future = std::async(std::launch::async, [&] { return work(tracker); });
  std::optional<py::error_already_set> raised;
  std::size_t shown = 0;
  {
    py::gil_scoped_release release;
    while (future.wait_for(std::chrono::milliseconds(100)) != std::future_status::ready) {
      py::gil_scoped_acquire gil;
      if (raised)
        continue;
      if (PyErr_CheckSignals() != 0) {
        raised.emplace();
        tracker.stop_ = true;
        continue;
      }
      const std::size_t done = tracker.done_, total = tracker.total_;
      if (!progress.is_none() && total > 0 && done != shown) {
        shown = done;
        try {
          progress(done, total);
        } catch (py::error_already_set& e) {
          raised.emplace(std::move(e));
          tracker.stop_ = true;
        }
      }
    }
  }
  try {
    auto result = future.get();
    if (raised)  // the work finished before it saw the stop: still honour the interrupt
      throw std::move(*raised);
    if (!progress.is_none() && tracker.total_ > 0 && tracker.done_ != shown)
      progress(tracker.done_.load(), tracker.total_.load());
    return result;
  } catch (const api::Cancelled&) {
    if (raised)
      throw std::move(*raised);
    throw;
  }
}

}  // namespace riskplan::python
