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
};

void draw_panels(ViewerState& state, const PanelInputs& in);

}  // namespace isocast::cli
