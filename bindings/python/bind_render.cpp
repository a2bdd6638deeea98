// Cameras, render settings, renderers (cpu, gl) and frames. Renders release the GIL; frames hand
// out their images as numpy views.
#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <sstream>
#include <thread>

#include "bindings.h"
#include "isocast/adaptive.h"
#include "isocast/error.h"
#include "isocast/fidelity.h"
#include "isocast/view.h"
#ifdef ISOCAST_HAS_GL
#include "isocast/gl.h"
#endif

namespace isocast::python {
namespace {

// Runs jobs one at a time on its own thread, so that a GL renderer's context is made, used and
// destroyed on one thread whichever Python threads call render().
class RenderThread {
 public:
  RenderThread() : thread_([this] { loop(); }) {}
  ~RenderThread() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    ready_.notify_all();
    thread_.join();
  }
  RenderThread(const RenderThread&) = delete;
  RenderThread& operator=(const RenderThread&) = delete;

  // Blocks until `job` has run there; rethrows what it threw.
  void run(std::function<void()> job) {
    std::packaged_task<void()> task(std::move(job));
    std::future<void> done = task.get_future();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.push_back(std::move(task));
    }
    ready_.notify_one();
    done.get();
  }

 private:
  void loop() {
    for (;;) {
      std::packaged_task<void()> task;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        ready_.wait(lock, [this] { return stop_ || !queue_.empty(); });
        if (queue_.empty()) return;
        task = std::move(queue_.front());
        queue_.pop_front();
      }
      task();
    }
  }

  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::packaged_task<void()>> queue_;
  bool stop_ = false;
  std::thread thread_;  // last: starts once the members it uses exist
};

}  // namespace

// A renderer. The CPU backend keeps no state between renders and runs concurrent ones side by
// side; the GL backend's renders queue on its own thread.
struct PyRenderer {
  std::unique_ptr<Renderer> impl;
  std::unique_ptr<RenderThread> thread;  // set: impl lives and renders there
  std::string reason;                    // why make_renderer chose this backend

  PyRenderer() = default;
  PyRenderer(const PyRenderer&) = delete;
  PyRenderer& operator=(const PyRenderer&) = delete;
  ~PyRenderer() {
    if (thread) thread->run([this] { impl.reset(); });
  }

  // Call without the GIL.
  Frame render(const Volume& volume, const Camera& camera, const RenderSettings& settings) {
    if (!thread) return impl->render(volume, camera, settings);
    Frame frame;
    thread->run([&] { frame = impl->render(volume, camera, settings); });
    return frame;
  }
};

// The adaptive n over a PyRenderer: the C++ AdaptiveRenderer, driving the PyRenderer (whose GL
// renderer may live on a thread of its own) through a forwarding Renderer.
struct PyAdaptive {
  struct Forward final : Renderer {
    PyRenderer* r;
    explicit Forward(PyRenderer* p) : r(p) {}
    Backend backend() const override { return r->impl->backend(); }
    void set_options(const RendererOptions& o) override { r->impl->set_options(o); }
    void prefetch(const Volume& v) override { r->impl->prefetch(v); }  // no GL call: any thread
    Frame render(const Volume& v, const Camera& c, const RenderSettings& s) override {
      return r->render(v, c, s);
    }
  };
  Forward forward;
  AdaptiveRenderer adaptive;
  PyAdaptive(PyRenderer* r, const ControllerParams& p) : forward(r), adaptive(forward, p) {}
};

namespace {

// A backend by name (make_renderer). A GL context is made, used and destroyed on one thread, so
// a renderer that may be GL lives on a thread of its own; one that turned out to be the CPU
// leaves it, and renders concurrently from any thread.
std::unique_ptr<PyRenderer> make_py_renderer(const std::string& name,
                                             const RendererOptions& options) {
  auto out = std::make_unique<PyRenderer>();
  if (name == "cpu") {
    out->impl = make_renderer(name, options, &out->reason);
    return out;
  }
  out->thread = std::make_unique<RenderThread>();
  {
    py::gil_scoped_release nogil;  // making a context can take a while
    out->thread->run([&] { out->impl = make_renderer(name, options, &out->reason); });
  }
  if (out->impl->backend() == Backend::Cpu) out->thread.reset();
  return out;
}

py::tuple gl_probe() {
#ifdef ISOCAST_HAS_GL
  std::string info;
  const bool ok = gl_available(&info);
  return py::make_tuple(ok, info);
#else
  return py::make_tuple(false, std::string("built without the GL backend (ISOCAST_WITH_GL=OFF)"));
#endif
}

// The library's message for no surfaces names the CLI's --iso; from Python, name the argument.
void check_surfaces(const RenderSettings& settings, const char* who) {
  if (settings.surfaces.empty())
    throw InputError(std::string(who) +
                     ": no isosurface given (settings.surfaces is empty; isocast.render takes "
                     "iso=VALUE)");
}

PyFrame render(PyRenderer& r, const PyVolume& v, const Camera& camera,
               const RenderSettings& settings) {
  check_surfaces(settings, "Renderer.render");
  // Copies made under the GIL; the Volume copy shares the voxels.
  const Volume volume = v.volume;
  const RenderSettings s = settings;
  PyFrame out;
  out.volume_source = volume.source;
  {
    py::gil_scoped_release nogil;
    out.frame = r.render(volume, camera, s);
  }
  return out;
}

py::dict stats_dict(const PyFrame& f) {
  return py::module_::import("json").attr("loads")(to_json(f.frame.stats));
}

// 'minmax' or 'none'.
SkipMode to_skip_mode(const py::object& v) {
  const std::string name = py::str(v);
  if (const std::optional<SkipMode> m = parse_skip_mode(name)) return *m;
  throw InputError("skip '" + name + "': expected 'minmax' or 'none'");
}

// 'exact' or 'sampled'.
Intersect to_intersect(const std::string& name) {
  if (const std::optional<Intersect> i = parse_intersect(name)) return *i;
  throw InputError("intersect '" + name + "': expected 'exact' or 'sampled'");
}

py::dict fidelity_dict(const Fidelity& f) {
  py::dict d = py::module_::import("json").attr("loads")(to_json(f));
  d["psnr_db"] = f.psnr_db;  // inf rather than JSON's null, for Python's arithmetic
  d["identical"] = f.identical();
  return d;
}

template <class T>
py::object view_or_none(const Image<T>& image, py::handle self) {
  if (image.empty()) return py::none();
  return image_view(py::dtype::of<T>(), image.width, image.height, 1, image.pixels.data(), self);
}

}  // namespace

void bind_render(py::module_& m) {
  py::enum_<ViewPreset>(m, "ViewPreset",
                        "Anatomical viewpoints in RAS world: Anterior puts the viewer in front of "
                        "the face.")
      .value("Anterior", ViewPreset::Anterior)
      .value("Posterior", ViewPreset::Posterior)
      .value("Left", ViewPreset::Left)
      .value("Right", ViewPreset::Right)
      .value("Superior", ViewPreset::Superior)
      .value("Inferior", ViewPreset::Inferior);

  py::class_<CameraParams>(m, "CameraParams",
                           "The orbit camera's parameters; make_orbit_camera turns them into a "
                           "Camera that frames a volume.")
      .def(py::init([](double azimuth, double elevation, double zoom, double fov, bool orthographic,
                       int width, int height) {
             CameraParams p;
             p.azimuth_deg = azimuth;
             p.elevation_deg = elevation;
             p.zoom = zoom;
             p.fov_deg = fov;
             p.orthographic = orthographic;
             p.width = width;
             p.height = height;
             return p;
           }),
           py::arg("azimuth_deg") = 0.0, py::arg("elevation_deg") = 0.0, py::arg("zoom") = 1.0,
           py::arg("fov_deg") = 30.0, py::arg("orthographic") = false, py::arg("width") = 512,
           py::arg("height") = 512)
      .def_readwrite("azimuth_deg", &CameraParams::azimuth_deg,
                     "Degrees about the superior axis (+z): 0 anterior (viewer at +y), 90 the "
                     "patient's left, 180 posterior.")
      .def_readwrite("elevation_deg", &CameraParams::elevation_deg,
                     "Degrees towards superior; +90 looks down from above.")
      .def_readwrite("zoom", &CameraParams::zoom,
                     "Magnification; 1 fits the volume's bounding sphere to the image height.")
      .def_readwrite("fov_deg", &CameraParams::fov_deg, "Vertical field of view (perspective).")
      .def_readwrite("orthographic", &CameraParams::orthographic,
                     "Orthographic projection instead of perspective.")
      .def_readwrite("width", &CameraParams::width, "Image width in pixels.")
      .def_readwrite("height", &CameraParams::height, "Image height in pixels.")
      .def("apply", &CameraParams::apply, py::arg("preset"),
           "Sets azimuth and elevation to a ViewPreset's.")
      .def(
          "apply",
          [](CameraParams& p, const std::string& name) {
            const auto preset = parse_view_preset(name);
            if (!preset)
              throw InputError("view '" + name +
                               "': expected anterior, posterior, left, right, superior or "
                               "inferior");
            p.apply(*preset);
          },
          py::arg("preset"), "Sets azimuth and elevation to a view's, by name ('anterior', ...).")
      .def("__repr__", [](const CameraParams& p) {
        std::ostringstream o;
        o << "CameraParams(azimuth_deg=" << p.azimuth_deg << ", elevation_deg=" << p.elevation_deg
          << ", zoom=" << p.zoom << ", fov_deg=" << p.fov_deg
          << ", orthographic=" << (p.orthographic ? "True" : "False") << ", width=" << p.width
          << ", height=" << p.height << ")";
        return o.str();
      });

  py::class_<Camera>(m, "Camera",
                     "A camera in world space: every backend builds the same rays from it.")
      .def(py::init<>())
      .def_readwrite("eye", &Camera::eye,
                     "World position of the eye (perspective) or of the image centre's ray origin "
                     "(orthographic).")
      .def_readwrite("forward", &Camera::forward, "Unit view direction.")
      .def_readwrite("right", &Camera::right, "Unit world direction of the image's +x.")
      .def_readwrite("up", &Camera::up,
                     "Unit world direction of the image's up (row 0 is the top).")
      .def_readwrite("half_height", &Camera::half_height,
                     "tan(fov/2)/zoom (perspective) or the world half-height (orthographic).")
      .def_readwrite("orthographic", &Camera::orthographic, "Parallel rays along forward.")
      .def_readwrite("width", &Camera::width, "Image width in pixels.")
      .def_readwrite("height", &Camera::height, "Image height in pixels.")
      .def(
          "ray",
          [](const Camera& c, double px, double py) {
            Vec3 o, d;
            c.ray(px, py, o, d);
            return py::make_tuple(o, d);
          },
          py::arg("px"), py::arg("py"),
          "(origin, direction) of the ray through the centre of pixel (px, py); row 0 is the "
          "top.");
  m.def(
      "make_orbit_camera",
      [](const PyVolume& v, const CameraParams& p) { return make_orbit_camera(v.volume, p); },
      py::arg("volume"), py::arg("params"),
      "The Camera for `params` that frames the volume (its bounding sphere fills the image "
      "height at zoom 1).");

  py::class_<Surface>(m, "Surface",
                      "An isosurface: a value in data units and an RGBA colour (0..1) whose "
                      "alpha is its opacity. Opaque ends the ray; transparent is composited "
                      "front to back.")
      .def(py::init([](double value, Rgba color) {
             return Surface{value, color};
           }),
           py::arg("value") = 0.0, py::arg("color") = Rgba{},
           "color: (r, g, b) or (r, g, b, a), each in 0..1.")
      .def_readwrite("value", &Surface::value, "The isovalue in data units (HU for CT).")
      .def_readwrite("color", &Surface::color, "(r, g, b, a) in 0..1; a is the opacity.")
      .def("__repr__", [](const Surface& s) {
        std::ostringstream o;
        o << "Surface(" << s.value << ", (" << s.color.r << ", " << s.color.g << ", " << s.color.b
          << ", " << s.color.a << "))";
        return o.str();
      });

  py::enum_<Method>(m, "Method", "How rays find the surfaces.")
      .value("Baseline", Method::Baseline, "The plain ray caster: every pixel marched.")
      .value("TwoPass", Method::TwoPass,
             "Belyaev et al. 2018: a 1/n pass finds where rays meet the surface, the full pass "
             "starts next to it and skips empty pixels.");

  py::class_<Shading>(m, "Shading", "Blinn-Phong with a headlight, two-sided.")
      .def(py::init<>())
      .def_readwrite("ambient", &Shading::ambient, "Ambient coefficient.")
      .def_readwrite("diffuse", &Shading::diffuse, "Diffuse coefficient.")
      .def_readwrite("specular", &Shading::specular, "Specular coefficient.")
      .def_readwrite("shininess", &Shading::shininess, "Blinn-Phong exponent.");

  const RenderSettings defaults;  // the library's, stated once
  py::class_<RenderSettings>(m, "RenderSettings",
                             "What to render and how. `surfaces` is copied in and out: assign a "
                             "whole list (settings.surfaces = [...]), appending to it does not "
                             "change the settings.")
      .def(py::init([](std::vector<Surface> surfaces, Method method, int n, int cull_footprint,
                       double step, int refine_iterations, Rgba background, bool growth,
                       const py::object& skip, std::vector<int> skip_cells, bool skip_voxels,
                       bool certify, const std::string& intersect) {
             RenderSettings s;
             s.intersect = to_intersect(intersect);
             s.surfaces = std::move(surfaces);
             s.method = method;
             s.n = n;
             s.cull_footprint = cull_footprint;
             s.step = step;
             s.refine_iterations = refine_iterations;
             s.background = background;
             s.growth = growth;
             s.skip = to_skip_mode(skip);
             s.skip_cells = std::move(skip_cells);
             s.skip_voxels = skip_voxels;
             s.certify = certify;
             return s;
           }),
           py::arg("surfaces") = std::vector<Surface>{}, py::arg("method") = defaults.method,
           py::arg("n") = defaults.n, py::arg("cull_footprint") = defaults.cull_footprint,
           py::arg("step") = defaults.step, py::arg("refine_iterations") = defaults.refine_iterations,
           py::arg("background") = defaults.background, py::arg("growth") = defaults.growth,
           py::arg("skip") = skip_mode_name(defaults.skip), py::arg("skip_cells") = defaults.skip_cells,
           py::arg("skip_voxels") = defaults.skip_voxels, py::arg("certify") = defaults.certify,
           py::arg("intersect") = intersect_name(defaults.intersect))
      .def_readwrite("surfaces", &RenderSettings::surfaces,
                     "List of Surface, front to back order "
                     "does not matter.")
      .def_readwrite("method", &RenderSettings::method, "Method.Baseline or Method.TwoPass.")
      .def_readwrite("n", &RenderSettings::n, "Two-pass reduction factor of the auxiliary image.")
      .def_readwrite("cull_footprint", &RenderSettings::cull_footprint,
                     "Texels per side two-pass reads before culling a pixel: 2 (the paper's) or "
                     "4 (adds the ring around it).")
      .def_readwrite("growth", &RenderSettings::growth,
                     "Two-pass: missed pixels next to a hit search again in front of where pass "
                     "2 started them (finds thin rims between the auxiliary image's rays).")
      .def_readwrite("step", &RenderSettings::step,
                     "World mm between samples; 0: half the smallest voxel spacing.")
      .def_readwrite("refine_iterations", &RenderSettings::refine_iterations,
                     "Bisection steps inside the crossing step.")
      .def_readwrite("background", &RenderSettings::background, "(r, g, b, a) in 0..1.")
      .def_readwrite("shading", &RenderSettings::shading,
                     "Shading coefficients (copied in and out).")
      .def_property(
          "skip", [](const RenderSettings& s) { return std::string(skip_mode_name(s.skip)); },
          [](RenderSettings& s, const py::object& v) { s.skip = to_skip_mode(v); },
          "'minmax' (skip what the volume's min-max pyramid proves empty; the same image) or "
          "'none' (march every sample).")
      .def_readwrite("skip_cells", &RenderSettings::skip_cells,
                     "The pyramid's cell sides in voxel cells, finest first (powers of two).")
      .def_readwrite("skip_voxels", &RenderSettings::skip_voxels,
                     "Inside an active cell, also skip voxel cells whose 8 voxels cannot hold a "
                     "crossing (the same image).")
      .def_property(
          "intersect",
          [](const RenderSettings& s) { return std::string(intersect_name(s.intersect)); },
          [](RenderSettings& s, const std::string& v) { s.intersect = to_intersect(v); },
          "'exact' (the true isosurface of the trilinear field, solved per voxel cell; the "
          "default) or 'sampled' (samples every `step` mm refined by bisection, as the paper).")
      .def_readwrite("certify", &RenderSettings::certify,
                     "Two-pass: start each pixel where the pyramid proves its cell's rays empty "
                     "(the baseline's image, bit for bit); False trusts T as the paper does.");

  py::class_<PyFrame>(m, "Frame",
                      "A rendered frame. The image properties are numpy views into the frame "
                      "(no copy), valid while any of them or the Frame lives.")
      .def_property_readonly(
          "color",
          [](py::object self) {
            const auto& img = self.cast<const PyFrame&>().frame.color;
            return image_view(py::dtype::of<std::uint8_t>(), img.width, img.height, 4,
                              img.pixels.data(), self);
          },
          "(H, W, 4) uint8 RGBA, row 0 at the top.")
      .def_property_readonly(
          "depth",
          [](py::object self) {
            return view_or_none(self.cast<const PyFrame&>().frame.depth, self);
          },
          "(H, W) float32: world distance from the ray origin to the first hit; +inf on a miss.")
      .def_property_readonly(
          "layer",
          [](py::object self) {
            return view_or_none(self.cast<const PyFrame&>().frame.layer, self);
          },
          "(H, W) int8: index in settings.surfaces of the first surface hit, -1 on a miss.")
      .def_property_readonly(
          "pixel_class",
          [](py::object self) {
            return view_or_none(self.cast<const PyFrame&>().frame.pixel_class, self);
          },
          "(H, W) uint8 pixel classes of the two-pass algorithm (pixel_class_names() gives their "
          "names by value); the baseline traces every pixel.")
      .def_property_readonly(
          "aux_depth",
          [](py::object self) {
            return view_or_none(self.cast<const PyFrame&>().frame.aux_depth, self);
          },
          "Two-pass: the auxiliary image T's first-hit depth at 1/n resolution; None otherwise.")
      .def_property_readonly(
          "aux_layer",
          [](py::object self) {
            return view_or_none(self.cast<const PyFrame&>().frame.aux_layer, self);
          },
          "Two-pass: T's first-hit layer (int8, -1 miss); None otherwise.")
      .def_property_readonly(
          "width", [](const PyFrame& f) { return f.frame.color.width; }, "Width in pixels.")
      .def_property_readonly(
          "height", [](const PyFrame& f) { return f.frame.color.height; }, "Height in pixels.")
      .def_property_readonly("stats", &stats_dict,
                             "The CLI's --stats object as a dict: samples by pass and pixel "
                             "class, times (ms), backend, method, step, and the volume's source.")
      .def(
          "class_image", [](const PyFrame& f) { return rgba_array(class_image(f.frame)); },
          "The pixel classes as the paper's Fig. 4 colours: (H, W, 4) uint8.")
      .def(
          "aux_image",
          [](const PyFrame& f) {
            if (f.frame.aux_depth.empty())
              throw InputError("aux_image needs a two-pass frame (Method.TwoPass)");
            return rgba_array(aux_image(f.frame));
          },
          "The auxiliary image T as a picture (near is bright, tinted by layer): (h, w, 4) "
          "uint8.")
      .def("__repr__", [](const PyFrame& f) {
        return "<isocast.Frame " + std::to_string(f.frame.color.width) + "x" +
               std::to_string(f.frame.color.height) + " " + backend_name(f.frame.stats.backend) +
               " " + method_name(f.frame.stats.method) + ">";
      });

  py::class_<PyRenderer>(m, "Renderer",
                         "A rendering backend (make_cpu_renderer, make_gl_renderer, "
                         "make_backend).")
      .def_property_readonly(
          "name", [](const PyRenderer& r) { return backend_name(r.impl->backend()); },
          "'cpu' or 'gl'.")
      .def_readonly("reason", &PyRenderer::reason, "Why make_backend chose this backend.")
      .def(
          "set_options",
          [](PyRenderer& r, int threads, bool hardware_filtering, int max_brick_size,
             bool count_samples) {
            RendererOptions o;
            o.cpu.threads = threads;
            o.gl.hardware_filtering = hardware_filtering;
            o.gl.max_brick_size = max_brick_size;
            o.gl.count_samples = count_samples;
            r.impl->set_options(o);
          },
          py::arg("threads") = CpuOptions{}.threads,
          py::arg("hardware_filtering") = GlOptions{}.hardware_filtering,
          py::arg("max_brick_size") = GlOptions{}.max_brick_size,
          py::arg("count_samples") = GlOptions{}.count_samples,
          "The backend's options for the next frames: CPU threads (0: all), and the GL "
          "backend's hardware filtering, brick size and sample counters (make_gl_renderer).")
      .def(
          "render",
          [](PyRenderer& r, const PyVolume& v, const CameraParams& p, const RenderSettings& s) {
            return render(r, v, make_orbit_camera(v.volume, p), s);
          },
          py::arg("volume"), py::arg("camera"), py::arg("settings"),
          R"(Renders `volume` and returns a Frame.

camera: CameraParams (an orbit camera that frames the volume) or a Camera.
The GIL is released while rendering, so other Python threads run meanwhile; a CPU renderer
renders concurrently from several threads, a GL renderer one render at a time.
Raises InputError for settings that cannot be rendered (no surfaces, bad n or step, a size
outside 1..16384).)")
      .def("render", &render, py::arg("volume"), py::arg("camera"), py::arg("settings"))
      .def(
          "compare_with_exact",
          [](PyRenderer& r, const PyVolume& v, const CameraParams& p, const RenderSettings& s,
             PyFrame& f) {
            const PyFrame exact =
                render(r, v, make_orbit_camera(v.volume, p), exact_reference_settings(s));
            f.frame.stats.vs_exact = compare_frames(f.frame, exact.frame, f.frame.stats.step);
            return fidelity_dict(*f.frame.stats.vs_exact);
          },
          py::arg("volume"), py::arg("camera"), py::arg("settings"), py::arg("frame"),
          "Renders the exact surface of the view (the exact full traversal) and returns "
          "`frame`'s fidelity against it as a dict (also in frame.stats['fidelity']"
          "['vs_exact']): what a sampled frame steps over; 0 wrong pixels for an exact one.")
      .def("__repr__", [](const PyRenderer& r) {
        return std::string("<isocast.Renderer '") + backend_name(r.impl->backend()) + "'>";
      });

  py::class_<ControllerParams>(m, "ControllerParams",
                               "Bounds and S thresholds of the adaptive n (docs/design.md).")
      .def(py::init<>())
      .def_readwrite("n_min", &ControllerParams::n_min)
      .def_readwrite("n_max", &ControllerParams::n_max)
      .def_readwrite("n_start", &ControllerParams::n_start)
      .def_readwrite("s_high", &ControllerParams::s_high)
      .def_readwrite("s_low", &ControllerParams::s_low)
      .def_readwrite("choose_method", &ControllerParams::choose_method,
                     "Certified frames: also take the skipping baseline where the cost model "
                     "finds it cheaper (docs/design.md).")
      .def_readwrite("baseline_frames", &ControllerParams::baseline_frames,
                     "Baseline frames before two-pass is predicted again.")
      .def_readwrite("predict", &ControllerParams::predict,
                     "Start each image size from a prediction instead of n_start: for the "
                     "paper's uncertified frames a probe (two-pass at probe_n on the image "
                     "probe_scale times smaller), for certified ones n_start_certified.")
      .def_readwrite("probe_scale", &ControllerParams::probe_scale)
      .def_readwrite("probe_n", &ControllerParams::probe_n)
      .def_readwrite("n_start_certified", &ControllerParams::n_start_certified,
                     "With predict on, where certified frames of a new image size start, "
                     "without a probe (every n draws the same image there).")
      .def_readwrite("probe_certified", &ControllerParams::probe_certified,
                     "Probe certified frames too, as the paper's are.")
      .def_readwrite("hold_tolerance", &ControllerParams::hold_tolerance,
                     "Certified: n moves to the fastest n only when it is this much cheaper.");
  py::class_<PyAdaptive>(m, "AdaptiveRenderer",
                         R"(Two-pass with the adaptive n, frame after frame (the CLI's --n auto).

Each render uses the n chosen from the frame before (the first of an image size: certified,
n_start_certified; the paper's frames, the n a probe predicts); the Frame's stats record T's lone and
tooth counts, S and next_n. On the GL backend T is analysed on a worker thread while the GPU
draws pass 2.)")
      .def(py::init([](PyRenderer& r, const ControllerParams& p) {
             return std::make_unique<PyAdaptive>(&r, p);
           }),
           py::arg("renderer"), py::arg("params") = ControllerParams{}, py::keep_alive<1, 2>())
      .def_property_readonly(
          "n", [](const PyAdaptive& a) { return a.adaptive.controller().n(); },
          "The n the next render will use.")
      .def(
          "render",
          [](PyAdaptive& a, const PyVolume& v, const CameraParams& p, const RenderSettings& s) {
            check_surfaces(s, "AdaptiveRenderer.render");
            const Volume volume = v.volume;
            const RenderSettings settings = s;
            PyFrame out;
            out.volume_source = volume.source;
            py::gil_scoped_release nogil;
            out.frame = a.adaptive.render(volume, make_orbit_camera(volume, p), settings);
            return out;
          },
          py::arg("volume"), py::arg("camera"), py::arg("settings"),
          "Renders with the controller's n (method and n of `settings` are ignored).")
      .def(
          "settle",
          [](PyAdaptive& a, const PyVolume& v, const CameraParams& p, const RenderSettings& s,
             int max_frames) {
            check_surfaces(s, "AdaptiveRenderer.settle");
            const Volume volume = v.volume;
            const RenderSettings settings = s;
            PyFrame out;
            out.volume_source = volume.source;
            py::gil_scoped_release nogil;
            out.frame =
                a.adaptive.settle(volume, make_orbit_camera(volume, p), settings, max_frames);
            return out;
          },
          py::arg("volume"), py::arg("camera"), py::arg("settings"), py::arg("max_frames") = 8,
          "Renders the same view until the controller keeps its n (at most max_frames times) "
          "and returns the last Frame, as the CLI's --n auto does; certified, the first frame "
          "(at n_start_certified) is the image every n gives, so it is the one returned.");
  m.def(
      "analyze_aux",
      [](py::array_t<std::int8_t, py::array::c_style | py::array::forcecast> layers) {
        if (layers.ndim() != 2) throw InputError("analyze_aux: expected a 2-D (H, W) array");
        Image<std::int8_t> t(int(layers.shape(1)), int(layers.shape(0)));
        std::copy(layers.data(), layers.data() + layers.size(), t.pixels.begin());
        const AuxAnalysis a = analyze_aux(t);
        py::dict d;
        d["texels"] = a.texels, d["hits"] = a.hits, d["lone"] = a.lone, d["tooth"] = a.tooth;
        d["S"] = a.s;
        return d;
      },
      py::arg("aux_layer"),
      "Lone and tooth texels of T's layer image (-1 = miss) and S, as a dict.");

  m.def(
      "make_cpu_renderer",
      [](int threads) {
        RendererOptions o;
        o.cpu.threads = threads;
        return make_py_renderer("cpu", o);
      },
      py::arg("threads") = CpuOptions{}.threads, "The CPU reference backend (threads 0: all).");
  m.def(
      "make_gl_renderer",
      [](bool hardware_filtering, int max_brick_size, bool count_samples) {
        RendererOptions o;
        o.gl.hardware_filtering = hardware_filtering;
        o.gl.max_brick_size = max_brick_size;
        o.gl.count_samples = count_samples;
        return make_py_renderer("gl", o);
      },
      py::arg("hardware_filtering") = GlOptions{}.hardware_filtering,
      py::arg("max_brick_size") = GlOptions{}.max_brick_size,
      py::arg("count_samples") = GlOptions{}.count_samples,
      "The OpenGL 4.5 compute backend with its own headless EGL context. hardware_filtering: "
      "trilinear samples by the texture unit (faster, not bit-identical to the CPU). "
      "max_brick_size: the largest brick side in voxels (0: GL_MAX_3D_TEXTURE_SIZE; smaller "
      "forces bricks, which render the same; stats['bricks'] counts them). count_samples: the "
      "stats variant's sample counters (False: faster, samples 0). Raises InputError, saying "
      "what was tried, when no context can be made or the build has no GL. It keeps the texture "
      "of the volume it last rendered while that Volume lives: after changing voxels in place, "
      "call volume.modified().");
  m.def(
      "make_backend",
      [](const std::string& name, int threads) {
        RendererOptions o;
        o.cpu.threads = threads;
        return make_py_renderer(name, o);
      },
      py::arg("name"), py::arg("threads") = CpuOptions{}.threads,
      "'cpu', 'gl', or 'auto' (gl when a context can be made on a GPU and the build has it, "
      "else cpu: a software rasterizer such as llvmpipe is slower than the CPU reference), as "
      "the CLI's --backend; Renderer.reason and every frame's stats['backend_reason'] say why. "
      "threads: the CPU backend's (0: all).");
  m.def("gl_available", &gl_probe,
        "(ok, info): whether a headless OpenGL 4.5 context can be made here; info is the GL "
        "renderer string, or what was tried and why it failed.");

  m.def(
      "resolve_step",
      [](const PyVolume& v, const RenderSettings& s) { return resolve_step(v.volume, s); },
      py::arg("volume"), py::arg("settings"), "The sample step (mm) the settings resolve to.");
  m.def(
      "pixel_class_names",
      [] {
        std::vector<std::string> names;
        for (int i = 0; i < kPixelClassCount; ++i) names.push_back(pixel_class_name(PixelClass(i)));
        return names;
      },
      "Names of the pixel classes by value: traced, culled, inner, outline, layer_change.");

  m.def(
      "compare_frames",
      [](const PyFrame& test, const PyFrame& reference, std::optional<double> step) {
        const double h = step.value_or(reference.frame.stats.step);
        if (!(h > 0)) throw InputError("compare_frames: step must be positive");
        return fidelity_dict(compare_frames(test.frame, reference.frame, h));
      },
      py::arg("test"), py::arg("reference"), py::arg("step") = py::none(),
      "Fidelity of `test` against `reference` (same camera and size) as a dict: hit/miss and "
      "layer mismatches, depth errors in steps (step: the reference's by default), colour "
      "errors, psnr_db (inf when identical), identical.");
  m.def(
      "difference_image",
      [](const PyFrame& test, const PyFrame& reference, float gain) {
        if (test.frame.color.width != reference.frame.color.width ||
            test.frame.color.height != reference.frame.color.height)
          throw InputError("difference_image: frames of different sizes");
        return rgba_array(difference_image(test.frame, reference.frame, gain));
      },
      py::arg("test"), py::arg("reference"), py::arg("gain") = 8.0f,
      "The paper's Fig. 6 difference image, (H, W, 4) uint8: black where equal, colour "
      "differences times `gain`, hit/miss mismatches magenta, layer mismatches yellow.");

  py::class_<SavedView>(m, "View",
                        "A saved view, the JSON file of the viewer's 'save view' and of `isocast "
                        "render --view-file`: the volume it was made on, camera, surfaces, "
                        "method, n (0: auto) and growth.")
      .def(py::init<>())
      .def_readwrite("volume", &SavedView::volume, "A path or builtin:NAME ('' if unknown).")
      .def_readwrite("builtin_size", &SavedView::builtin_size, "Voxels per axis of a built-in.")
      .def_readwrite("camera", &SavedView::camera, "CameraParams (copied in and out).")
      .def_readwrite("surfaces", &SavedView::surfaces,
                     "List of Surface; empty: none saved (copied in and out).")
      .def_readwrite("method", &SavedView::method, "Method.Baseline or Method.TwoPass.")
      .def_readwrite("n", &SavedView::n, "Two-pass n in 1..64, or 0 for the adaptive n.")
      .def_readwrite("growth", &SavedView::growth, "Two-pass growth on or off.")
      .def_property(
          "skip", [](const SavedView& v) { return std::string(skip_mode_name(v.skip)); },
          [](SavedView& v, const py::object& s) { v.skip = to_skip_mode(s); },
          "'minmax' or 'none' (RenderSettings.skip).")
      .def("to_json", &view_to_json, "The view file's JSON text.");
  m.def("read_view", &read_view_file, py::arg("path"),
        "Reads a view file; InputError naming the file and the key for a bad one.");
  m.def("write_view", &write_view_file, py::arg("path"), py::arg("view"), "Writes a view file.");
  m.def("view_from_json", &view_from_json, py::arg("text"), py::arg("origin") = "<string>",
        "Parses view JSON text; `origin` starts every error message.");
}

}  // namespace isocast::python
