// What the page's worker holds: one volume, a CPU renderer with the adaptive n, the last frame.
// Every call takes and returns JSON text, and a call that fails returns {"error": "..."} with
// the library's message (InputError naming the file and the problem), so that the page can
// show it: an exception does not cross into JavaScript with its message in this emscripten.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "isocast/adaptive.h"
#include "isocast/histogram.h"
#include "isocast/render.h"
#include "isocast/volume.h"
#include "core/minmax_pyramid.h"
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
  const auto& pixels() const { return frame_.color.pixels; }
  // ... and its layers (-1: a miss), for the tests' hit/miss comparisons.
  const auto& layers() const { return frame_.layer.pixels; }
  // A view preset's azimuth and elevation ({"azimuth", "elevation"}), and the view a volume
  // opens with: SavedView{}'s defaults (the adaptive n, certified two-pass, exact) and the
  // volume's surfaces.
  std::string preset(const std::string& name) const;
  std::string default_view() const;

  // The largest volume the page accepts, in bytes: the 2 GiB heap less room for frames.
  static std::size_t memory_limit();

  // The WebGL2 backend's frame (web/src/webgl2/, session_gpu.cpp), in steps around the GPU's:
  // gpu_begin(request, as render()'s plus "bricks" and "stride", the volume texture's brick
  // grid) builds the frame's FrameParams (gpu_params()) with the GPU controller's n and method
  // when n is auto, and answers what to draw; after pass 1 the page copies T's words (t0, t3:
  // 8 words a texel) into gpu_words(...) and calls gpu_analyze() while pass 2 draws; then pass
  // 2's words (4 a pixel) and gpu_end(timings), which decodes the frame (pixels() as after
  // render()), feeds the controller and answers as render() does.
  std::string gpu_begin(const std::string& request);
  const std::vector<std::uint8_t>& gpu_params() const { return gpu_.params; }
  const PyramidWords& gpu_pyramid() const;
  // The volume as the GPU's 3-D texture holds it: {"format": "u8" | "i8" | "u16" | "i16" |
  // "f32", "dims"}; gpu_voxels() its voxels (converted to float where no integer format fits).
  std::string gpu_volume();
  std::pair<const std::uint8_t*, std::size_t> gpu_voxels() const;
  std::vector<std::uint32_t>& gpu_words(std::size_t count);
  std::string gpu_analyze();
  std::string gpu_end(const std::string& timings);

 private:
  // Makes `volume` the session's, step 0 of `time_steps`, with these surfaces or, unset, a
  // file's defaults.
  void take(Volume volume, std::optional<std::vector<Surface>> surfaces,
            std::int64_t time_steps = 1);
  // A request's camera and settings (render(), gpu_begin()).
  struct View {
    Camera camera;
    RenderSettings settings;
    bool adaptive = false, compare = false;
    int threads = 1;
  };
  View view_of(const std::string& request) const;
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
  // The WebGL2 frame in flight and the GPU's own controller (no probe: it would be a frame of
  // its own on the GPU; the controller starts at n_start and learns from the frames).
  struct Gpu {
    std::vector<std::uint8_t> params;  // FrameParams
    std::vector<std::uint8_t> voxels;  // as the texture holds them; empty until asked
    std::vector<std::uint32_t> words;  // T's or the image's words, from the page
    std::shared_ptr<const MinMaxPyramid> pyramid;
    View view;
    FrameStats stats;
    std::optional<AnalysisStats> analysis;
    AdaptiveController controller{gpu_controller_params()};
  } gpu_;
  static ControllerParams gpu_controller_params();
};

}  // namespace isocast::web
