// The last seconds of rendered frames, for the live panel's plots.
#pragma once

#include <deque>
#include <vector>

#include "isocast/render.h"

namespace isocast::cli {

class StatsHistory {
 public:
  explicit StatsHistory(double seconds = 10) : seconds_(seconds) {}
  // A frame rendered at time `now` (seconds); drops the frames older than the window.
  void add(double now, const FrameStats& stats);
  double seconds() const { return seconds_; }

  struct Entry {
    double at;
    float time_ms, pass1_ms, pass2_ms, samples, n;
    float s;  // T's (lone + tooth) / texels, 0 where T was not analysed
  };
  // One figure per kept frame, oldest first, e.g. series(&Entry::time_ms).
  std::vector<float> series(float Entry::*field) const;

 private:
  double seconds_;
  std::deque<Entry> frames_;
};

}  // namespace isocast::cli
