// What the viewer shows and what its panels, keys and script ask for. The rendering part is a
// SavedView, so saving it is exactly what `isocast render --view-file` reads back.
#pragma once

#include <cstdint>
#include <string>

#include "isocast/view.h"
#include "overlay.h"

namespace isocast::cli {

struct ViewerState {
  SavedView view;     // camera (its size follows the window), surfaces, method, n
  CameraParams home;  // where R and "reset view" return to
  Overlay overlay = Overlay::Image;
  int render_scale = 1;  // frames at 1/render_scale of the window, shown enlarged (slow GPUs)
  bool panels = true;
  bool continuous = false;  // render every frame, not only when something changed
  // A time series: the step on screen, whether it plays, and at how many steps a second.
  std::int64_t time_step = 0;
  bool playing = false;
  float play_fps = 10;
  bool quit = false;

  // Requests, carried out by the viewer loop before the next frame; empty: none.
  std::string screenshot;  // PNG of the next frame, drawn without the panels
  std::string save_view, load_view, open_volume;
  // Paths the panels' file fields show.
  std::string screenshot_path = "isocast_view.png", view_path = "isocast_view.json";
  std::string volume_path;
};

}  // namespace isocast::cli
