// The suite's progress on stderr (stderr_progress.h): on a terminal one bar redrawn in place,
// otherwise a plain line at every tenth of the work or every 30 s, for logs.
#pragma once

#include "stderr_progress.h"

namespace isocast::bench {

using cli::format_duration;
using cli::stderr_is_tty;

class Progress : public cli::Progress {
 public:
  Progress(int steps, double work, bool tty)
      : cli::Progress("bench", steps, work, tty ? Output::Bar : Output::Lines) {}
};

}  // namespace isocast::bench
