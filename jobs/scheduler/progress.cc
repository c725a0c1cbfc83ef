#include "jobs/scheduler/progress.h"

#include <unistd.h>

#include <cstdio>

#include "engine/core/text.h"

namespace lemca::jobs {
namespace {

using text::Duration;

constexpr int kWidth = 160;  // live lines are cut to this many characters

}  // namespace

Progress::Progress(bool enabled) : enabled_(enabled), tty_(::isatty(2) != 0) {}

void Progress::BeginGeneration(int generation, int heavy_jobs, int parallelism) {
  std::lock_guard<std::mutex> lock(mu_);
  generation_ = generation;
  heavy_total_ = heavy_jobs;
  heavy_done_ = 0;
  heavy_seconds_ = 0.0;
  parallelism_ = parallelism < 1 ? 1 : parallelism;
  begin_ = Clock::now();
}

std::string Progress::Header() const {
  const double elapsed = std::chrono::duration<double>(Clock::now() - begin_).count();
  std::string h = "[gen " + std::to_string(generation_) + "] " + std::to_string(heavy_done_) + "/" +
                  std::to_string(heavy_total_) + " training/evaluation jobs done, " +
                  Duration(elapsed) + " elapsed";
  if (heavy_done_ > 0 && heavy_done_ < heavy_total_) {
    const double per_job = heavy_seconds_ / heavy_done_;
    const double eta = per_job * (heavy_total_ - heavy_done_) / parallelism_;
    h += ", ETA ~" + Duration(eta);
  }
  return h;
}

void Progress::Clear() {
  if (!tty_ || drawn_ == 0) return;
  for (int i = 0; i < drawn_; ++i) std::fputs("\x1b[1A\x1b[2K", stderr);
  drawn_ = 0;
}

void Progress::Redraw() {
  if (!enabled_ || !tty_) return;
  Clear();
  if (live_.empty()) return;  // nothing running: no live block
  std::string block = Header().substr(0, kWidth) + "\n";
  drawn_ = 1;
  for (const auto& [label, line] : live_) {
    block += ("  " + label + ": " + line).substr(0, kWidth) + "\n";
    ++drawn_;
  }
  std::fputs(block.c_str(), stderr);
  std::fflush(stderr);
}

void Progress::Started(const std::string& label) {
  std::lock_guard<std::mutex> lock(mu_);
  started_[label] = Clock::now();
  if (!enabled_) return;
  live_[label] = "started";
  if (tty_) {
    Redraw();
  } else {
    std::fprintf(stderr, "[%s] started\n", label.c_str());
  }
}

void Progress::StartedQuietly(const std::string& label) {
  std::lock_guard<std::mutex> lock(mu_);
  started_[label] = Clock::now();
}

void Progress::Dismiss(const std::string& label) {
  std::lock_guard<std::mutex> lock(mu_);
  started_.erase(label);
  printed_.erase(label);
  if (live_.erase(label) > 0 && enabled_) {
    Clear();
    Redraw();
  }
}

void Progress::Update(const std::string& label, const std::string& line) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!enabled_) return;
  live_[label] = line;
  const auto now = Clock::now();
  if (tty_) {
    Redraw();
    return;
  }
  auto it = printed_.find(label);
  if (it == printed_.end() || now - it->second > std::chrono::seconds(10)) {
    printed_[label] = now;
    std::fprintf(stderr, "[%s] %s\n", label.c_str(), line.c_str());
  }
}

void Progress::Finished(const std::string& label, const std::string& outcome, bool heavy) {
  std::lock_guard<std::mutex> lock(mu_);
  double seconds = 0.0;
  if (auto it = started_.find(label); it != started_.end()) {
    seconds = std::chrono::duration<double>(Clock::now() - it->second).count();
    started_.erase(it);
  }
  if (heavy) {
    ++heavy_done_;
    heavy_seconds_ += seconds;
  }
  live_.erase(label);
  printed_.erase(label);
  if (!enabled_) return;
  Clear();
  std::fprintf(stderr, "[%s] %s (%s)\n", label.c_str(), outcome.c_str(), Duration(seconds).c_str());
  if (!tty_ && heavy) std::fprintf(stderr, "%s\n", Header().c_str());
  Redraw();
}

void Progress::Fresh(bool heavy) {
  std::lock_guard<std::mutex> lock(mu_);
  if (heavy && heavy_total_ > 0) --heavy_total_;
}

void Progress::Note(const std::string& text) {
  std::lock_guard<std::mutex> lock(mu_);
  Clear();
  std::fprintf(stderr, "%s\n", text.c_str());
  Redraw();
}

}  // namespace lemca::jobs
