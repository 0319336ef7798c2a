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

}  // namespace riskplan
