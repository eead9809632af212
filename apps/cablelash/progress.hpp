#pragma once
// Progress of a long command on stderr: a bar with rate and ETA redrawn in place when
// stderr is a terminal, a plain line every few seconds otherwise, nothing when quiet.
#include <chrono>
#include <cstdio>
#include <functional>
#include <string>

#include <unistd.h>

namespace cablelash::cli {

/// Called on every progress update, quiet or not: a host that runs a command in-process
/// (the Python module) stops it here on Ctrl-C by throwing. Empty in the executable.
inline std::function<void()> progress_hook;

class ProgressReporter {
 public:
  ProgressReporter(std::string label, bool quiet, double line_interval_s = 5.0)
      : label_(std::move(label)), quiet_(quiet), terminal_(::isatty(2) != 0), interval_(line_interval_s),
        start_(Clock::now()), last_(start_) {}

  /// `done` of `total`, `first` of them done before this process started (resumed).
  void update(std::size_t done, std::size_t total, std::size_t first) {
    if (progress_hook) progress_hook();
    if (quiet_) return;
    const auto now = Clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    const bool finished = done >= total;
    if (!finished && since < (terminal_ ? 0.1 : interval_) && done != first) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0.0 ? static_cast<double>(done - first) / elapsed : 0.0;
    const double eta = rate > 0.0 ? static_cast<double>(total - done) / rate : 0.0;
    const double share = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
    char text[200];
    if (terminal_) {
      constexpr int kWidth = 30;
      std::string bar(kWidth, '-');
      const auto full = static_cast<std::size_t>(share * kWidth);
      bar.replace(0, full, full, '#');
      std::snprintf(text, sizeof text, "\r%s [%s] %zu/%zu %3.0f%%  %.1f runs/s  ETA %s ", label_.c_str(), bar.c_str(),
                    done, total, 100.0 * share, rate, duration(eta).c_str());
      std::fputs(text, stderr);
      if (finished) std::fputs("\n", stderr);
    } else {
      std::snprintf(text, sizeof text, "%s: %zu/%zu runs (%.0f%%), %.1f runs/s, ETA %s\n", label_.c_str(), done,
                    total, 100.0 * share, rate, duration(eta).c_str());
      std::fputs(text, stderr);
    }
    std::fflush(stderr);
  }

 private:
  using Clock = std::chrono::steady_clock;
  static std::string duration(double s) {
    char b[32];
    const long total = static_cast<long>(s + 0.5);
    std::snprintf(b, sizeof b, "%ld:%02ld", total / 60, total % 60);
    return b;
  }
  std::string label_;
  bool quiet_, terminal_;
  double interval_;
  Clock::time_point start_, last_;
};

}  // namespace cablelash::cli
