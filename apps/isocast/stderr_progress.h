// Progress on stderr for what a user waits for (the bench, a large render, a DICOM series): on a
// terminal one bar redrawn in place (steps done/total, elapsed, ETA when the work is known,
// what runs now); for logs a plain line at every tenth of the work or every 30 s; or nothing.
#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <string>

namespace isocast::cli {

class Progress {
 public:
  enum class Output { Bar, Lines, Off };
  // `steps` planned, costing `work` in all (any unit; the ETA is elapsed time scaled by the
  // work left over the work done). Work 0: the costs are unknown; the bar then moves by steps
  // (and parts of them) and shows no ETA. `label` starts the plain lines ("bench: ...").
  Progress(std::string label, int steps, double work, Output output);
  ~Progress();  // erases the bar
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // One step done, that cost `work`; `what` names the next one.
  void advance(double work, const std::string& what);
  // Shows `what` without counting work; `part` (0..1) of the current step is done.
  void note(const std::string& what, double part = 0);
  // A LoadOptions::progress for the current step: notes "`what`: slice 12/300" and the part.
  std::function<void(std::size_t, std::size_t, const std::string&)> files(std::string what);
  // Erases the bar, so that other output starts on a clean line; the next note redraws it.
  void clear();
  void finish();  // erases the bar and says how long it all took

 private:
  void draw(const std::string& what, double part);
  using Clock = std::chrono::steady_clock;
  std::string label_;
  int steps_, steps_done_ = 0;
  double total_, done_ = 0;
  Output output_;
  Clock::time_point start_ = Clock::now(), last_line_ = start_, last_draw_{};
  bool drawn_ = false;  // the bar is on screen
  int last_tenth_ = 0;
};

// Bar when stderr is a terminal, else `otherwise`.
Progress::Output stderr_progress(Progress::Output otherwise);
bool stderr_is_tty();
std::string format_duration(double seconds);  // "1:05", "12:40", "1:02:03"

}  // namespace isocast::cli
