#pragma once
// The one parallel loop of riskplan (issue 14 part 4): the path POF's sample blocks, the risk
// map's events, `study`'s combinations and the planner's sweeps all run through it, so they follow
// one rule for threads, order and errors. Tasks write their results to per-index slots, which
// makes every result independent of the thread count and of the machine's load.

#include <cstddef>
#include <functional>

namespace riskplan {

/// Threads a `threads` setting stands for: the value itself, or one per core for 0 (at least 1).
unsigned resolve_threads(unsigned threads);

/// Runs task(i) once for every i in [0, n) on up to resolve_threads(threads) threads (the
/// calling thread is one of them; n <= 1 or one thread runs inline, in order). Indices are handed
/// out in increasing order, so callers put their largest tasks first. When tasks throw, no index
/// above the lowest failing one starts; every started task finishes; then the exception of the
/// lowest failing index is rethrown, so that which error the caller sees does not depend on the
/// thread count or on timing.
void parallel_for(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& task);

/// Watching a parallel loop from the calling thread (progress bars, cancellation, callbacks
/// that must run on the caller, such as Python's).
struct ParallelWatch {
  /// Called on the calling thread with the tasks finished so far and n, about every interval_s
  /// and whenever a task finishes, and once more after the last; false stops the loop (no task
  /// starts after it; the started ones finish).
  std::function<bool(std::size_t done, std::size_t total)> poll;
  double interval_s = 0.1;  ///< [s], > 0
};

/// parallel_for with every task on worker threads (up to resolve_threads(threads), at least one)
/// while the calling thread runs watch.poll. Returns false when poll stopped the loop, true when
/// every task ran. A task's exception is rethrown as by parallel_for; an exception thrown by
/// poll stops the loop and is rethrown after the tasks in flight finished (a task's first).
bool parallel_for(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& task,
                  const ParallelWatch& watch);

}  // namespace riskplan
