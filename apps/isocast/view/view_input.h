// The mouse and keys on the image (where no panel takes them): drag to orbit, scroll to zoom,
// R resets the view, 1-6 the anatomical presets, H hides the panels, Esc quits.
#pragma once

#include "state.h"

namespace isocast::cli {

void handle_view_input(ViewerState& state);
// The home camera at the current window size (R, and the panel's "reset view").
void reset_camera(ViewerState& state);

}  // namespace isocast::cli
