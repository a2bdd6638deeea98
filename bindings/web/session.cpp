#include "session.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <utility>

#include "core/stats_json.h"
#include "io/file_util.h"
#include "io/nrrd_header.h"
#include "io/volume_headers.h"
#include "io/voxel_data.h"
#include "isocast/builtin.h"
#include "isocast/camera.h"
#include "isocast/error.h"
#include "isocast/fidelity.h"
#include "isocast/io.h"
#include "isocast/view.h"
#include "json_guard.h"
#include "nifti_volume.h"

namespace isocast::web {

namespace {

using Json = nlohmann::ordered_json;

constexpr std::size_t kHeapBytes = std::size_t(2) << 30;  // the link's MAXIMUM_MEMORY
// What a frame, the min-max pyramid and the worker's copies need beside the voxels.
constexpr std::size_t kHeadroomBytes = std::size_t(256) << 20;


// Moves the camera across the view: `pan` in half image heights at the volume's centre.
void apply_pan(Camera& camera, const Volume& volume, double pan_x, double pan_y) {
  Vec3 lo, hi;
  volume.world_bounds(lo, hi);
  const double scale =
      camera.orthographic ? camera.half_height
                          : camera.half_height * length((lo + hi) * 0.5 - camera.eye);
  camera.eye = camera.eye + camera.right * (pan_x * scale) + camera.up * (pan_y * scale);
}

// The readers the web build has, by extension (NIfTI comes through begin_nifti): step
// options.time_step of the file, and, when asked, the file's number of steps (from its header,
// read again: only on opening, not for each step).
Volume read_file(const std::string& path, const LoadOptions& options,
                 std::int64_t* time_steps = nullptr) {
  const std::string name = detail::to_lower(path);
  if (name.ends_with(".nrrd") || name.ends_with(".nhdr")) {
    if (time_steps)
      *time_steps =
          detail::read_nrrd_volume_header(path, detail::read_nrrd_header(path)).time_steps;
    return read_nrrd(path, options);
  }
  if (name.ends_with(".mha") || name.ends_with(".mhd")) {
    if (time_steps) *time_steps = detail::read_metaimage_header(path).time_steps;
    return read_metaimage(path, options);
  }
  throw_file_error(path, "unknown format: the page opens NIfTI (.nii, .nii.gz), NRRD (.nrrd, "
                         ".nhdr) and MetaImage (.mha, .mhd) files");
}

}  // namespace

Session::Session() : renderer_(make_cpu_renderer()) {}

std::size_t Session::memory_limit() { return kHeapBytes - kHeadroomBytes; }

void Session::take(Volume volume, std::optional<std::vector<Surface>> surfaces,
                   std::int64_t time_steps) {
  volume_ = std::move(volume);
  time_steps_ = time_steps;
  time_step_ = 0;
  histogram_ = compute_histogram(volume_);
  if (surfaces) {
    surfaces_ = std::move(*surfaces);
  } else {  // as the CLI and the viewer open a file: the first suggested isovalue, opaque
    const std::vector<double> iso = suggest_isovalues(histogram_, 1);
    surfaces_.clear();
    if (!iso.empty()) surfaces_.push_back({iso.front(), {0.9f, 0.8f, 0.7f, 1}});
  }
  adaptive_ = std::make_unique<AdaptiveRenderer>(*renderer_);
  frame_ = Frame{};
  gpu_ = Gpu{};
}

std::string Session::open_file(const std::string& path) {
  return guarded([&] {
    volume_ = Volume{};  // its memory back before the next is read
    file_.clear();
    nifti_.reset();
    LoadOptions options;
    options.memory_limit = memory_limit();
    std::int64_t time_steps = 1;
    Volume v = read_file(path, options, &time_steps);
    take(std::move(v), std::nullopt, time_steps);
    file_ = path;
    return info();
  });
}

std::string Session::open_builtin(const std::string& name, int size) {
  return guarded([&] {
    volume_ = Volume{};
    file_.clear();
    nifti_.reset();
    if (size < 2 || size > kMaxBuiltinSize)
      throw InputError("built-in size " + std::to_string(size) + ": give 2.." +
                       std::to_string(kMaxBuiltinSize));
    BuiltinVolume b = make_builtin(name, size);
    take(std::move(b.volume), std::move(b.surfaces));
    return info();
  });
}

std::string Session::begin_nifti(const std::string& header) {
  return guarded([&] {
    volume_ = Volume{};
    file_.clear();
    nifti_.reset();  // stays unset if the header is refused
    nifti_ = parse_nifti_header(header);
    pending_step_.reset();
    return allocate_nifti_step(0);
  });
}

std::string Session::allocate_nifti_step(std::int64_t step) {
  const NiftiHeader& h = *nifti_;
  const std::size_t bytes = Volume::checked_byte_size(h.dims, h.stored, h.name);
  if (bytes > memory_limit())
    throw_file_error(h.name, "the volume needs " + std::to_string(bytes >> 20) +
                                 " MiB, more than the page's " +
                                 std::to_string(memory_limit() >> 20) +
                                 " MiB (the 2 GiB WebAssembly heap less room for the frames)");
  pending_ = Volume{};
  pending_ = Volume::allocate(h.dims, h.stored, h.name);
  return Json{{"address", reinterpret_cast<std::uintptr_t>(pending_.data())},
              {"bytes", bytes},
              {"offset", std::uint64_t(step) * bytes}}
      .dump();
}

std::string Session::finish_nifti() {
  return guarded([&] {
    if (pending_.empty() || !nifti_) throw InputError("finish_nifti without begin_nifti");
    Volume v = decode_nifti(std::move(pending_), *nifti_);
    pending_ = Volume{};
    if (pending_step_) {
      volume_ = std::move(v);
      time_step_ = *std::exchange(pending_step_, std::nullopt);
      gpu_.voxels.clear();
    } else {
      take(std::move(v), std::nullopt, nifti_->time_steps);
    }
    return info();
  });
}

std::string Session::step(int step) {
  return guarded([&] {
    if (volume_.empty()) throw InputError("no volume is open");
    detail::check_time_step(volume_.source, step, time_steps_);
    if (step == time_step_) return info();  // shown already (a built-in's only step)
    volume_ = Volume{};  // one step in the heap at a time
    if (nifti_) {
      pending_step_ = step;
      return allocate_nifti_step(step);
    }
    LoadOptions options;
    options.memory_limit = memory_limit();
    options.time_step = step;
    volume_ = read_file(file_, options);
    time_step_ = step;
    gpu_.voxels.clear();
    return info();
  });
}

std::string Session::info() const {
  return guarded([&] {
    if (volume_.empty()) throw InputError("no volume is open");
    const ValueRange r = volume_.range();
    const Geometry& g = volume_.geometry();
    Json counts = Json::array();
    for (std::uint64_t c : histogram_.counts) counts.push_back(c);
    return Json{{"source", volume_.source},
                {"dims", {volume_.dims()[0], volume_.dims()[1], volume_.dims()[2]}},
                {"type", scalar_name(volume_.type())},
                {"bytes", volume_.byte_size()},
                {"spacing", {g.spacing.x, g.spacing.y, g.spacing.z}},
                {"range", {r.min, r.max}},
                {"time_steps", time_steps_},
                {"time_step", time_step_},
                {"histogram", {{"min", histogram_.min}, {"max", histogram_.max},
                               {"counts", counts}}},
                {"suggested", suggest_isovalues(histogram_, 3)}}
        .dump();
  });
}

Session::View Session::view_of(const std::string& request) const {
  if (volume_.empty()) throw InputError("no volume is open");
  const Json req = Json::parse(request);
  SavedView view = view_from_json(req.at("view").dump(), "the page's view");
  view.camera.width = req.at("width").get<int>();
  view.camera.height = req.at("height").get<int>();
  View v;
  RenderSettings& settings = v.settings;
  settings.surfaces = view.surfaces.empty() ? surfaces_ : view.surfaces;
  settings.intersect = view.intersect;
  settings.method = view.method;
  settings.growth = view.growth;
  settings.skip = view.skip;
  settings.certify = view.certify;
  if (view.n > 0) settings.n = view.n;
  v.adaptive = view.n == 0;
  v.camera = make_orbit_camera(volume_, view.camera);
  if (req.contains("pan"))
    apply_pan(v.camera, volume_, req["pan"].at(0).get<double>(), req["pan"].at(1).get<double>());
  v.threads = req.value("threads", 1);
  v.compare = req.value("compare", false);
  return v;
}

std::string Session::render(const std::string& request) {
  return guarded([&] {
    const View v = view_of(request);
    RendererOptions options;
    options.cpu.threads = v.threads;
    renderer_->set_options(options);
    frame_ = v.adaptive ? adaptive_->render(volume_, v.camera, v.settings)
                        : renderer_->render(volume_, v.camera, v.settings);
    Json out{{"stats", stats_json(frame_.stats)}};
    if (v.compare)
      out["fidelity"] =
          fidelity_json(compare_with_exact(*renderer_, volume_, v.camera, v.settings, frame_));
    return out.dump();
  });
}

std::string Session::preset(const std::string& name) const {
  return guarded([&] {
    const std::optional<ViewPreset> p = parse_view_preset(name);
    if (!p) throw InputError("view '" + name + "': no such preset");
    CameraParams c;
    c.apply(*p);
    return Json{{"azimuth", c.azimuth_deg}, {"elevation", c.elevation_deg}}.dump();
  });
}

std::string Session::default_view() const {
  return guarded([&] {
    SavedView v;
    v.volume = volume_.source;
    v.surfaces = surfaces_;
    return view_to_json(v);
  });
}

}  // namespace isocast::web
