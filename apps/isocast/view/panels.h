// The viewer's ImGui panels: volume, isosurfaces, method and overlays, camera, files, and the
// live frame statistics. They change `state` (and put requests in it); nothing else.
#pragma once

#include <optional>
#include <string>

#include "isocast/fidelity.h"
#include "isocast/histogram.h"
#include "isocast/volume.h"
#include "state.h"
#include "stats_history.h"

namespace isocast::cli {

struct PanelInputs {
  const Volume& volume;
  const Histogram& histogram;
  const StatsHistory& history;
  const FrameStats* last = nullptr;  // the frame on screen (its comparison with the difference
                                     // overlay), null before the first
  std::string window_renderer, backend_note;  // the window's GL; which backend renders, and why
  std::string message;                        // the last error, shown in red
  // A time series: its steps and what the step on screen cost to get (read ahead, or waited).
  std::int64_t time_steps = 1;
  double step_read_ms = 0, step_pyramid_ms = 0, step_wait_ms = 0;
};

void draw_panels(ViewerState& state, const PanelInputs& in);

}  // namespace isocast::cli
