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
#include "nifti_volume.h"

namespace isocast::web {

class Session {
 public:
  Session();

  // A NRRD or MetaImage file that the worker wrote into the module's file system, read by the
  // library's readers: its step 0; the volume's description (info()) or an error. The worker
  // keeps a 4-D file there while it is open, for step().
  std::string open_file(const std::string& path);
  // A built-in volume (builtin.h) of `size` voxels per axis.
  std::string open_builtin(const std::string& name, int size);
  // A NIfTI file that nifti-reader-js parsed (nifti_volume.h): begin_nifti allocates step 0's
  // voxels as the header stores them and returns {"address", "bytes", "offset"}: the worker
  // copies `bytes` from `offset` in the file's voxels (which it keeps for step(), when 4-D) to
  // `address`; finish_nifti decodes them (byte order, scaling, geometry) into the session's
  // volume and returns info().
  std::string begin_nifti(const std::string& header);
  std::string finish_nifti();
  // Step `step` of the volume open, in place of the one shown (one step in the heap at a time;
  // the surfaces, the histogram and the adaptive n stay): of a NRRD, info(); of a NIfTI, what
  // begin_nifti returns, for the worker to copy and finish_nifti. A step the volume does not
  // have is the readers' message naming the file and its steps, and the step shown stays.
  std::string step(int step);

  // The volume: dims, type, spacing, value range, time steps and the step shown, histogram
  // (log-scaled by the page, as the viewer does; of the step first shown, as the viewer keeps
  // it) and suggested isovalues.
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
  // Makes `volume` the session's, step 0 of `time_steps`, with these surfaces or, unset, a
  // file's defaults.
  void take(Volume volume, std::optional<std::vector<Surface>> surfaces,
            std::int64_t time_steps = 1);
  // Allocates step `step` of the open NIfTI in pending_; begin_nifti's answer.
  std::string allocate_nifti_step(std::int64_t step);

  Volume volume_;
  std::vector<Surface> surfaces_;  // the volume's default surfaces
  Histogram histogram_;
  std::int64_t time_steps_ = 1, time_step_ = 0;
  // Where the volume's other steps are read from: the NRRD or MetaImage file, or the NIfTI's
  // header (the worker holds its voxels); neither for a built-in.
  std::string file_;
  std::optional<NiftiHeader> nifti_;
  Volume pending_;                            // a NIfTI step, until finish_nifti
  std::optional<std::int64_t> pending_step_;  // set: pending_ is another step of the open one
  std::unique_ptr<Renderer> renderer_;
  std::unique_ptr<AdaptiveRenderer> adaptive_;
  Frame frame_;
};

}  // namespace isocast::web
