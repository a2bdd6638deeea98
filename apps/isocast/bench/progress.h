// The suite's progress on stderr: on a terminal one bar redrawn in place (steps done/total,
// elapsed, ETA, what runs now); otherwise a plain line at every tenth of the work or every 30 s.
#pragma once

#include <chrono>
#include <string>

namespace isocast::bench {

class Progress {
 public:
  // `steps` planned, costing `work` in all (any unit; the ETA is elapsed time scaled by the
  // work left over the work done).
  Progress(int steps, double work, bool tty);
  // One step done, that cost `work`; `what` names the next one.
  void advance(double work, const std::string& what);
  void note(const std::string& what);  // shows `what` without counting work
  void finish();

 private:
  void draw(const std::string& what);
  using Clock = std::chrono::steady_clock;
  int steps_, steps_done_ = 0;
  double total_, done_ = 0;
  bool tty_;
  Clock::time_point start_ = Clock::now(), last_line_ = start_;
  int last_tenth_ = 0;
};

bool stderr_is_tty();
std::string format_duration(double seconds);  // "1:05", "12:40", "1:02:03"

}  // namespace isocast::bench
