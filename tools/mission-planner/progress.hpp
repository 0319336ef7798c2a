#pragma once
// A progress bar on stderr for work longer than about a second, drawn only when stderr is a
// terminal (and not with --quiet or --json), so pipes and logs stay clean.

#include <atomic>
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

#include "cli_common.hpp"

namespace riskplan::cli {

/// Counts finished work items and redraws "label [#####     ] 42% 3.1 s" on stderr at most ten
/// times a second, after the first second. advance() is safe to call from several threads.
class Progress {
 public:
  /// A bar for `total` items; shown only when stderr is a terminal and `options` allow output.
  Progress(std::string label, std::size_t total, const CommonOptions& options);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Marks `items` more items as done.
  void advance(std::size_t items = 1);
  /// Clears the bar (also done by the destructor).
  void finish();
  /// True when the bar is drawn at all.
  bool enabled() const { return enabled_; }

 private:
  void draw(std::size_t done);

  std::string label_;
  std::size_t total_;
  std::atomic<bool> enabled_;
  bool drawn_ = false;
  std::atomic<std::size_t> done_{0};
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace riskplan::cli
