#include "progress.hpp"

#include <algorithm>
#include <cstdio>
#include <iostream>

#include <unistd.h>

namespace riskplan::cli {

namespace {
constexpr auto kFirstDraw = std::chrono::seconds(1);
constexpr auto kRedraw = std::chrono::milliseconds(100);
constexpr int kBarWidth = 30;
}  // namespace

Progress::Progress(std::string label, std::size_t total, const CommonOptions& options)
    : label_(std::move(label)),
      total_(std::max<std::size_t>(total, 1)),
      enabled_(!options.quiet && !options.json && ::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() {
  finish();
}

void Progress::advance(std::size_t items) {
  const std::size_t done = done_.fetch_add(items) + items;
  if (!enabled_)
    return;
  const auto now = std::chrono::steady_clock::now();
  if (now - start_ < kFirstDraw)
    return;
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock() || (drawn_ && now - last_draw_ < kRedraw))
    return;
  last_draw_ = now;
  draw(done);
}

void Progress::draw(std::size_t done) {
  const double fraction = std::min(1.0, static_cast<double>(done) / static_cast<double>(total_));
  const int filled = static_cast<int>(fraction * kBarWidth);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(kBarWidth - filled), ' ');
  char tail[64];
  std::snprintf(tail, sizeof tail, "] %3d%% %.1f s", static_cast<int>(fraction * 100.0), seconds);
  std::cerr << "\r" << label_ << " [" << bar << tail << std::flush;
  drawn_ = true;
}

void Progress::finish() {
  std::lock_guard lock(mutex_);
  if (drawn_) {
    std::cerr << "\r" << std::string(label_.size() + kBarWidth + 20, ' ') << "\r" << std::flush;
    drawn_ = false;
  }
  enabled_ = false;
}

}  // namespace riskplan::cli
