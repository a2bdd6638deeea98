#include "progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace isocast::bench {

bool stderr_is_tty() {
  return isatty(fileno(stderr)) != 0;
}

std::string format_duration(double seconds) {
  const long s = long(std::max(0.0, seconds) + 0.5);
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

Progress::Progress(int steps, double work, bool tty)
    : steps_(steps), total_(std::max(work, 1e-9)), tty_(tty) {}

void Progress::advance(double work, const std::string& what) {
  done_ = std::min(total_, done_ + work);
  steps_done_ = std::min(steps_, steps_done_ + 1);
  draw(what);
}

void Progress::note(const std::string& what) {
  draw(what);
}

void Progress::draw(const std::string& what) {
  const auto now = Clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double share = done_ / total_;
  const std::string eta = share > 0 ? format_duration(elapsed * (1 - share) / share) : "?";
  if (tty_) {
    constexpr int kWidth = 30;
    const int filled = int(share * kWidth);
    std::string bar(std::size_t(filled), '#');
    bar.resize(kWidth, '.');
    std::fprintf(stderr, "\r\033[K[%s] %d/%d  %s elapsed  ETA %s  %s", bar.c_str(), steps_done_,
                 steps_, format_duration(elapsed).c_str(), eta.c_str(), what.c_str());
    std::fflush(stderr);
    return;
  }
  const int tenth = int(share * 10);
  if (tenth > last_tenth_ || now - last_line_ > std::chrono::seconds(30)) {
    last_tenth_ = tenth;
    last_line_ = now;
    std::fprintf(stderr, "bench: %d/%d done, %s elapsed, ETA %s: %s\n", steps_done_, steps_,
                 format_duration(elapsed).c_str(), eta.c_str(), what.c_str());
  }
}

void Progress::finish() {
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  if (tty_) std::fprintf(stderr, "\r\033[K");
  std::fprintf(stderr, "bench: done in %s\n", format_duration(elapsed).c_str());
}

}  // namespace isocast::bench
