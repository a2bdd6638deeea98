// --script: steps the viewer runs one a frame, as a user would do them with the mouse and the
// panels; the CI test drives the viewer with it.
#pragma once

#include <string>
#include <vector>

#include "state.h"

namespace isocast::cli {

class Script {
 public:
  // "orbit=30,10;frames=3;screenshot=a.png;quit" (the steps are in `isocast view --help`).
  // Throws InputError naming the bad step, before any window opens.
  explicit Script(const std::string& text);

  bool done() const { return next_ >= steps_.size() && frames_left_ == 0; }
  // Applies the next step to `state` (a frames=N step holds for N frames). Returns true when
  // this frame must be rendered even if nothing changed.
  bool advance(ViewerState& state);

 private:
  struct Step {
    std::string key, text;  // text: a path
    double a = 0, b = 0;  // orbit's angles, zoom's factor, frames' count, n (0: auto), time
    Overlay overlay = Overlay::Image;
    Method method = Method::Baseline;
    SkipMode skip = SkipMode::MinMax;
    bool on = true;  // certify, play
  };
  std::vector<Step> steps_;
  std::size_t next_ = 0;
  int frames_left_ = 0;
};

}  // namespace isocast::cli
