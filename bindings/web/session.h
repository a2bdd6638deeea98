// What the page's worker holds: one volume, a CPU renderer with the adaptive n, the last frame.
// Every call takes and returns JSON text, and a call that fails returns {"error": "..."} with
// the library's message (InputError naming the file and the problem), so that the page can
// show it: an exception does not cross into JavaScript with its message in this emscripten.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "isocast/adaptive.h"
#include "isocast/histogram.h"
#include "isocast/render.h"
#include "isocast/volume.h"

namespace isocast::web {

class Session {
 public:
  Session();

  // A NRRD or MetaImage file that the worker wrote into the module's file system, read by the
  // library's readers; the volume's description (info()) or an error.
  std::string open_file(const std::string& path);
  // A built-in volume (builtin.h) of `size` voxels per axis.
  std::string open_builtin(const std::string& name, int size);
  // A NIfTI file that nifti-reader-js parsed (nifti_volume.h): begin_nifti allocates the
  // voxels as the header stores them and returns {"address": ...} for the worker to copy them
  // to; finish_nifti decodes them (byte order, scaling, geometry) into the session's volume.
  std::string begin_nifti(const std::string& header);
  std::string finish_nifti();

  // The volume: dims, type, spacing, value range, histogram (log-scaled by the page, as the
  // viewer does) and suggested isovalues.
  std::string info() const;
  // {"view": SavedView JSON (view.h), "width", "height", "pan": [x, y] (in half image heights
  // at the volume's centre), "threads", "compare": the exact full traversal's wrong pixels}:
  // renders, keeps the frame's colours for pixels(), returns the frame's stats.
  std::string render(const std::string& request);
  // The last frame's RGBA8 pixels, row 0 at the top (valid until the next render).
  const std::vector<Rgba8>& pixels() const { return frame_.color.pixels; }
  // A view preset's azimuth and elevation ({"azimuth", "elevation"}), and the view a volume
  // opens with: SavedView{}'s defaults (the adaptive n, certified two-pass, exact) and the
  // volume's surfaces.
  std::string preset(const std::string& name) const;
  std::string default_view() const;

  // The largest volume the page accepts, in bytes: the 2 GiB heap less room for frames.
  static std::size_t memory_limit();

 private:
  // Makes `volume` the session's, with these surfaces or, unset, a file's defaults.
  void take(Volume volume, std::optional<std::vector<Surface>> surfaces);

  Volume volume_;
  std::vector<Surface> surfaces_;  // the volume's default surfaces
  Histogram histogram_;
  std::string pending_header_;  // begin_nifti's header, until finish_nifti
  Volume pending_;
  std::unique_ptr<Renderer> renderer_;
  std::unique_ptr<AdaptiveRenderer> adaptive_;
  Frame frame_;
};

}  // namespace isocast::web
