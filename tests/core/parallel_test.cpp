#include "riskplan/core/parallel.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace riskplan {
namespace {

TEST(ParallelFor, RunsEveryIndexExactlyOnceForAnyThreadCount) {
  for (unsigned threads : {0u, 1u, 2u, 3u, 8u}) {
    std::vector<std::atomic<int>> runs(1000);
    parallel_for(runs.size(), threads, [&](std::size_t i) { ++runs[i]; });
    for (std::size_t i = 0; i < runs.size(); ++i)
      ASSERT_EQ(runs[i].load(), 1) << "index " << i << ", " << threads << " threads";
  }
  parallel_for(0, 4, [](std::size_t) { FAIL() << "no index to run"; });
}

TEST(ParallelFor, PerIndexSlotsGiveTheSameResultsForAnyThreadCount) {
  const auto run = [](unsigned threads) {
    std::vector<double> slots(257);
    parallel_for(slots.size(), threads, [&](std::size_t i) {
      double x = 0.0;
      for (std::size_t k = 1; k <= 100 + i; ++k)
        x += std::sin(static_cast<double>(k * i));
      slots[i] = x;
    });
    return slots;
  };
  const std::vector<double> one = run(1);
  EXPECT_EQ(run(2), one);
  EXPECT_EQ(run(5), one);
}

// Tasks 3 and 7 throw: whatever the thread count and the timing, the caller sees index 3's
// error, and every index below it ran.
TEST(ParallelFor, RethrowsTheErrorOfTheLowestFailingIndex) {
  for (unsigned threads : {1u, 2u, 4u}) {
    for (int repeat = 0; repeat < 20; ++repeat) {
      std::vector<std::atomic<int>> runs(50);
      try {
        parallel_for(runs.size(), threads, [&](std::size_t i) {
          ++runs[i];
          if (i == 3 || i == 7)
            throw std::runtime_error(std::to_string(i));
        });
        FAIL() << "no exception";
      } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "3") << threads << " threads";
      }
      for (std::size_t i = 0; i <= 3; ++i)
        EXPECT_EQ(runs[i].load(), 1) << i;
    }
  }
}

// The watched loop runs the tasks on workers and the watcher on the calling thread; the
// watcher's false stops it after the tasks in flight.
TEST(ParallelForWatched, PollsOnTheCallingThreadAndStopsWhenItSaysSo) {
  const auto caller = std::this_thread::get_id();
  std::atomic<int> ran{0};
  std::atomic<bool> task_on_caller{false};
  bool poll_elsewhere = false;
  std::size_t last_done = 0;
  const bool completed =
      parallel_for(200, 2,
                   [&](std::size_t) {
                     task_on_caller = task_on_caller || std::this_thread::get_id() == caller;
                     std::this_thread::sleep_for(std::chrono::milliseconds(1));
                     ++ran;
                   },
                   {[&](std::size_t done, std::size_t total) {
                      poll_elsewhere = poll_elsewhere || std::this_thread::get_id() != caller;
                      EXPECT_EQ(total, 200u);
                      EXPECT_GE(done, last_done);  // the count never goes back
                      last_done = done;
                      return done < 5;
                    },
                    0.01});
  EXPECT_FALSE(completed);
  EXPECT_FALSE(poll_elsewhere);
  EXPECT_FALSE(task_on_caller);
  EXPECT_GE(ran.load(), 5);
  EXPECT_LT(ran.load(), 200);  // 2 workers x 1 ms: stopped long before the end
  const bool all = parallel_for(30, 3, [&](std::size_t) {},
                                {[](std::size_t, std::size_t) { return true; }, 0.01});
  EXPECT_TRUE(all);
}

TEST(ParallelForWatched, RethrowsATaskErrorBeforeTheWatchersOwn) {
  const ParallelWatch throwing{
      [](std::size_t, std::size_t) -> bool { throw std::logic_error("watch"); }, 0.01};
  EXPECT_THROW(parallel_for(
                   10, 2, [](std::size_t) {}, throwing),
               std::logic_error);
  try {
    parallel_for(
        10, 2,
        [](std::size_t i) {
          if (i == 0)
            throw std::runtime_error("task");
        },
        throwing);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "task");
  }
}

TEST(ResolveThreads, ZeroMeansOnePerCoreAndAtLeastOne) {
  EXPECT_GE(resolve_threads(0), 1u);
  EXPECT_EQ(resolve_threads(3), 3u);
}

}  // namespace
}  // namespace riskplan
