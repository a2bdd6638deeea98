// A saved view: the camera, the isosurfaces and the method, as the small JSON file that the
// viewer (`isocast view`) writes and `isocast render --view-file` reads, so that a view found
// interactively renders headless at any size. The format is described in README.md ("Viewer").
#pragma once

#include <string>
#include <vector>

#include "isocast/camera.h"
#include "isocast/render.h"

namespace isocast {

inline constexpr int kViewFileVersion = 1;  // the "version" this build writes and reads

struct SavedView {
  std::string volume;      // the volume it was made on: a path or builtin:NAME ("" if unknown)
  int builtin_size = 128;  // voxels per axis, when `volume` is a built-in
  CameraParams camera;
  std::vector<Surface> surfaces;  // empty: none saved (the renderer's defaults apply)
  Method method = RenderSettings{}.method;
  int n = kDefaultAdaptiveN ? 0 : RenderSettings{}.n;  // 1..64; 0: adaptive (`--n auto`)
  bool growth = RenderSettings{}.growth;    // two-pass growth (RenderSettings::growth)
  SkipMode skip = RenderSettings{}.skip;    // empty-space skipping (RenderSettings::skip)
  bool certify = RenderSettings{}.certify;  // certified two-pass (RenderSettings::certify)
  Intersect intersect = RenderSettings{}.intersect;  // exact or sampled (RenderSettings::intersect)
};

// The view as JSON text (every key written). Colours keep their float values exactly.
std::string view_to_json(const SavedView& view);

// Parses JSON text; `origin` (a file name) starts every error message. Every key but "format"
// and "version" may be left out (the defaults above). Throws InputError "ORIGIN: KEY: problem"
// for text that is not JSON, another format or version, an unknown key (a typo), or a value
// of the wrong type or out of range (the same ranges as the `isocast render` options).
SavedView view_from_json(const std::string& text, const std::string& origin);

// The same on files; InputError naming the path when it cannot be read or written.
SavedView read_view_file(const std::string& path);
void write_view_file(const std::string& path, const SavedView& view);

}  // namespace isocast
