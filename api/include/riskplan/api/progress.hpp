#pragma once
// Progress and cancellation of long API calls (a ground station shows the first and offers the
// second). The hooks run on the thread that made the call, never on a worker thread.

#include <cstddef>
#include <functional>

#include "riskplan/core/error.hpp"

namespace riskplan::api {

/// Thrown by a long call whose Progress::cancel_requested returned true: the work items in
/// flight were finished, none was started after, and nothing was returned.
class Cancelled : public Error {
 public:
  using Error::Error;
};

/// Hooks of a long call. Both may be empty.
struct Progress {
  /// Called with (work items done, total) each time items finish, on the calling thread.
  std::function<void(std::size_t done, std::size_t total)> report;
  /// Polled on the calling thread every poll_interval_s (and when items finish); true stops the
  /// call with Cancelled. An exception it or `report` throws stops the call the same way and is
  /// then rethrown instead of Cancelled.
  std::function<bool()> cancel_requested;
  double poll_interval_s = 0.1;  ///< > 0 [s]
};

}  // namespace riskplan::api
