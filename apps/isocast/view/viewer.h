// `isocast view`: the interactive viewer. A GLFW window shows the frames of the library's own
// renderers (GL through its headless context, or the CPU reference) as a texture, under Dear
// ImGui panels; nothing here renders isosurfaces itself.
#pragma once

#include <string>
#include <vector>

#include "volume_options.h"

namespace isocast::cli {

struct ViewerOptions {
  std::string volume_spec;  // "": the view file's volume, else builtin:torus
  int builtin_size = 0;     // 0: the view file's, else 128
  VolumeOptions volume;
  std::vector<std::string> iso;  // --iso texts; replace the view file's surfaces
  std::string view_file;
  std::string size;  // window WxH; "": the view file's, else 960x640
  std::string backend = "auto";
  std::string script;  // steps run one a frame (script.h)
  // --skip minmax|none, --certify on|off, --intersect exact|sampled; "": the view file's
  std::string skip, certify, intersect;
};

// Runs the viewer until its window closes (or the script quits). Throws InputError for bad
// options, and when there is no display, with a message that points to `isocast render`.
int run_viewer(const ViewerOptions& options);

}  // namespace isocast::cli
