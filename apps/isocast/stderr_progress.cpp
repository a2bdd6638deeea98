#include "stderr_progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace isocast::cli {

bool stderr_is_tty() {
  return isatty(fileno(stderr)) != 0;
}

Progress::Output stderr_progress(Progress::Output otherwise) {
  return stderr_is_tty() ? Progress::Output::Bar : otherwise;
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

Progress::Progress(std::string label, int steps, double work, Output output)
    : label_(std::move(label)), steps_(std::max(steps, 1)), total_(work), output_(output) {}

Progress::~Progress() {
  clear();
}

void Progress::advance(double work, const std::string& what) {
  done_ = std::min(total_, done_ + work);
  steps_done_ = std::min(steps_, steps_done_ + 1);
  draw(what, 0);
}

void Progress::note(const std::string& what, double part) {
  draw(what, std::clamp(part, 0.0, 1.0));
}

std::function<void(std::size_t, std::size_t, const std::string&)> Progress::files(
    std::string what) {
  return
      [this, what = std::move(what)](std::size_t done, std::size_t total, const std::string& file) {
        note(what + ": " + file, total ? double(done) / double(total) : 0);
      };
}

void Progress::clear() {
  if (!drawn_) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
  drawn_ = false;
}

void Progress::draw(const std::string& what, double part) {
  if (output_ == Output::Off) return;
  const auto now = Clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const bool known = total_ > 0;
  const double share = known ? done_ / total_ : std::min(1.0, (steps_done_ + part) / steps_);
  if (output_ == Output::Bar) {
    // Parts come as often as every file of a series: a tenth of a second is smooth enough.
    if (part > 0 && drawn_ && now - last_draw_ < std::chrono::milliseconds(100)) return;
    constexpr int kWidth = 30;
    std::string bar(std::size_t(share * kWidth), '#');
    bar.resize(kWidth, '.');
    const std::string eta =
        !known ? "" : "  ETA " + (share > 0 ? format_duration(elapsed * (1 - share) / share) : "?");
    std::fprintf(stderr, "\r\033[K[%s] %d/%d  %s elapsed%s  %s", bar.c_str(), steps_done_, steps_,
                 format_duration(elapsed).c_str(), eta.c_str(), what.c_str());
    std::fflush(stderr);
    drawn_ = true;
    last_draw_ = now;
    return;
  }
  const int tenth = int(share * 10);
  if (tenth > last_tenth_ || now - last_line_ > std::chrono::seconds(30)) {
    last_tenth_ = tenth;
    last_line_ = now;
    const std::string eta =
        !known ? "" : ", ETA " + (share > 0 ? format_duration(elapsed * (1 - share) / share) : "?");
    std::fprintf(stderr, "%s: %d/%d done, %s elapsed%s: %s\n", label_.c_str(), steps_done_, steps_,
                 format_duration(elapsed).c_str(), eta.c_str(), what.c_str());
  }
}

void Progress::finish() {
  clear();
  if (output_ == Output::Off) return;
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  std::fprintf(stderr, "%s: done in %s\n", label_.c_str(), format_duration(elapsed).c_str());
}

}  // namespace isocast::cli
