// The viewer's loop: input and script steps change the state; a frame is rendered when the
// state differs from the one on screen (or every frame when asked), so a change shows on the
// next frame with nothing to preprocess.
#include "viewer.h"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "frame_texture.h"
#include "isocast/error.h"
#include "isocast/io.h"
#include "panels.h"
#include "script.h"
#include "state.h"
#include "stats_history.h"
#include "view_input.h"
#include "view_renderer.h"
#include "volume_source.h"
#include "window.h"

namespace isocast::cli {
namespace {

constexpr int kDefaultWidth = 960, kDefaultHeight = 640;
constexpr double kIdleWait_s = 0.25;  // how long an idle viewer sleeps waiting for events
// While the view moves, frames are rendered at the resolution the last frames' times say will
// hold kMotionFps, down to 1/kMaxMotionDivisor of the full image per side; the full image
// follows as soon as the view rests.
constexpr double kMotionFps = 30, kMaxMotionDivisor = 8;

// What moves the view: the camera and the surfaces (not the overlay or the method).
std::string motion_key(const SavedView& view) {
  SavedView m;
  m.camera = view.camera;
  m.surfaces = view.surfaces;
  return view_to_json(m);
}

// The volume on screen and what the panels show of it.
struct Shown {
  OpenedVolume opened;
  std::string spec;  // as given, for the saved view (files as an absolute path)
};

Shown open_shown(const std::string& spec, const LoadOptions& load, int builtin_size,
                 int builtin_steps) {
  Shown s;
  s.opened = open_volume(spec, load, builtin_size, builtin_steps);
  s.spec = builtin_name(spec) ? spec : std::filesystem::absolute(spec).string();
  return s;
}

// The state a run starts from: the view file, then the options given.
ViewerState initial_state(const ViewerOptions& o, const SavedView* file, const Shown& shown) {
  ViewerState st;
  if (file) st.view = *file;
  st.view.volume = shown.spec;
  st.view.builtin_size = o.builtin_size ? o.builtin_size : file ? file->builtin_size : 128;
  if (!o.iso.empty()) st.view.surfaces.clear();
  for (const std::string& text : o.iso) st.view.surfaces.push_back(parse_surface(text));
  if (st.view.surfaces.empty()) st.view.surfaces = shown.opened.default_surfaces();
  if (!o.size.empty())
    parse_size(o.size, st.view.camera.width, st.view.camera.height);
  else if (!file)
    st.view.camera.width = kDefaultWidth, st.view.camera.height = kDefaultHeight;
  if (!o.skip.empty()) st.view.skip = *parse_skip_mode(o.skip);  // CLI11 checked the name
  if (!o.certify.empty()) st.view.certify = o.certify == "on";
  if (!o.intersect.empty()) st.view.intersect = *parse_intersect(o.intersect);  // CLI11 checked
  st.home = st.view.camera;
  st.time_step = o.volume.time_step;
  st.volume_path = builtin_name(shown.spec) ? "" : shown.spec;
  return st;
}

class Viewer {
 public:
  Viewer(const std::string& backend, std::optional<Script> script, LoadOptions load,
         int builtin_steps, Shown shown, ViewerState state)
      : load_(std::move(load)),
        builtin_steps_(builtin_steps),
        shown_(std::move(shown)),
        state_(std::move(state)),
        script_(std::move(script)),
        renderer_(backend),
        window_(state_.view.camera.width, state_.view.camera.height,
                "isocast view: " + shown_.opened.volume.source),
        window_renderer_(window_.gl_renderer()) {
    open_stream();
  }

  int run() {
    bool busy = true;
    while (!window_.should_close()) {
      window_.begin_frame(busy ? 0 : kIdleWait_s);
      int w = 0, h = 0;
      window_.framebuffer_size(w, h);
      if (w > 0 && h > 0) state_.view.camera.width = w, state_.view.camera.height = h;
      const bool scripted = script_ && !script_->done();
      bool force = state_.continuous;
      if (scripted) force |= script_->advance(state_);
      handle_view_input(state_);
      carry_out_requests(scripted);
      if (state_.quit) window_.close();
      play(scripted);

      const std::string key = view_to_json(state_.view) + overlay_name(state_.overlay) +
                              std::to_string(state_.render_scale) + "@" +
                              std::to_string(shown_step_);
      const bool shot = !state_.screenshot.empty();
      // Moving: the camera or a surface changed since the frame on screen, or a mouse button
      // is held (a drag that pauses is still a drag). A screenshot is always the full image.
      const std::string motion = motion_key(state_.view);
      const bool moving = !shot && (motion != shown_motion_ || mouse_held());
      const bool reduced = last_divisor_ > 1;
      const bool rendered =
          (force || key != shown_key_ || adaptive_unsettled() || (reduced && !moving)) && w > 0 &&
          h > 0;
      if (rendered) render(key, scripted, moving ? motion_divisor() : 1.0);
      shown_motion_ = motion;
      texture_.draw_fullscreen();
      if (state_.panels && !shot) draw_panels(state_, panel_inputs());
      window_.render();
      if (shot) take_screenshot(scripted);
      window_.swap();
      busy = rendered || scripted || state_.continuous || state_.playing ||
             ImGui::IsAnyItemActive();
    }
    return 0;
  }

 private:
  // A time series streams its steps: read ahead (looping) while the current one is drawn.
  void open_stream() {
    stream_.reset();
    const VolumeSeries& series = shown_.opened.series;
    shown_step_ = std::min<std::int64_t>(state_.time_step, series.steps() - 1);
    state_.time_step = shown_step_;
    if (series.steps() < 2) return;
    StreamOptions so;
    so.memory_limit = load_.memory_limit;
    so.loop = true;
    stream_ = std::make_unique<StepStream>(series, so);
  }

  // Steps on while playing (scripts step one a frame), and shows the step asked for.
  void play(bool scripted) {
    const std::int64_t steps = shown_.opened.series.steps();
    if (!stream_) return;
    const double now = glfwGetTime();
    if (state_.playing && (scripted || now - last_step_time_ >= 1.0 / state_.play_fps)) {
      state_.time_step = (shown_step_ + 1) % steps;
      last_step_time_ = now;
    }
    state_.time_step = std::clamp<std::int64_t>(state_.time_step, 0, steps - 1);
    if (state_.time_step == shown_step_) return;
    attempt(scripted, [&] {
      StreamedStep got = stream_->get(state_.time_step);
      shown_.opened.volume = std::move(got.volume);
      shown_step_ = got.step;
      step_ = got;
      step_.volume = Volume();
      if (state_.playing)  // the step after it goes to the GPU while this one draws
        if (const auto next = stream_->ready((shown_step_ + 1) % steps)) renderer_.prefetch(*next);
    });
  }

  bool adaptive_unsettled() const {
    return state_.view.method == Method::TwoPass && state_.view.n == 0 && last_ &&
           last_->frame.stats.next_n != last_->frame.stats.n;
  }

  // A failure stops a script (exit 2, as a headless command would); interactively the panel
  // shows it and the viewer goes on.
  template <class F>
  void attempt(bool scripted, F&& f) {
    try {
      f();
    } catch (const InputError& e) {
      if (scripted) throw;
      message_ = e.what();
    }
  }

  void carry_out_requests(bool scripted) {
    if (!state_.open_volume.empty()) {
      const std::string spec = std::exchange(state_.open_volume, "");
      attempt(scripted, [&] {
        Shown opened = open_shown(spec, load_, state_.view.builtin_size, builtin_steps_);
        stream_.reset();  // the old series' reading thread stops first
        shown_ = std::move(opened);
        state_.time_step = 0;
        open_stream();
        state_.view.volume = shown_.spec;
        state_.view.surfaces = shown_.opened.default_surfaces();
        reset_camera(state_);
        message_.clear();
      });
    }
    if (!state_.load_view.empty()) {
      const std::string path = std::exchange(state_.load_view, "");
      attempt(scripted, [&] {
        SavedView v = read_view_file(path);
        v.camera.width = state_.view.camera.width;  // the window keeps its size
        v.camera.height = state_.view.camera.height;
        if (v.surfaces.empty()) v.surfaces = state_.view.surfaces;
        v.volume = state_.view.volume;  // the volume on screen stays (open another to change)
        v.builtin_size = state_.view.builtin_size;
        state_.view = v;
        message_.clear();
      });
    }
    if (!state_.save_view.empty()) {
      const std::string path = std::exchange(state_.save_view, "");
      attempt(scripted, [&] { write_view_file(path, state_.view); });
    }
  }

  static bool mouse_held() {
    const ImGuiIO& io = ImGui::GetIO();
    return std::any_of(std::begin(io.MouseDown), std::end(io.MouseDown), [](bool b) { return b; });
  }

  // The divisor of the image's sides that the time a pixel took in the last frames says will
  // render at kMotionFps: 1, or a quarter step from 1.25 up (few sizes, so that the adaptive n
  // predicts again only when the time a pixel takes really moves).
  double motion_divisor() const {
    if (ms_per_pixel_ <= 0) return 1;
    const int k = state_.render_scale;
    const double full = double((state_.view.camera.width + k - 1) / k) *
                        double((state_.view.camera.height + k - 1) / k);
    const double d = std::sqrt(full * ms_per_pixel_ * kMotionFps / 1000);
    if (d <= 1.1) return 1;
    return std::min(kMaxMotionDivisor, std::ceil(d * 4) / 4);
  }

  void render(const std::string& key, bool scripted, double divisor) {
    window_.release();
    try {
      SavedView view = state_.view;  // the saved view keeps the window's size
      const int k = state_.render_scale;
      view.camera.width = (view.camera.width + k - 1) / k;
      view.camera.height = (view.camera.height + k - 1) / k;
      view.camera.width = std::max(1, int(std::ceil(view.camera.width / divisor)));
      view.camera.height = std::max(1, int(std::ceil(view.camera.height / divisor)));
      const double t0 = glfwGetTime();
      ViewFrame f = renderer_.render(shown_.opened.volume, view, state_.overlay);
      // The time a pixel takes, over the last few frames (the whole render: probe and overlay).
      const double per_pixel = (glfwGetTime() - t0) * 1000 /
                               (double(view.camera.width) * double(view.camera.height));
      ms_per_pixel_ = ms_per_pixel_ > 0 ? 0.5 * (ms_per_pixel_ + per_pixel) : per_pixel;
      last_divisor_ = divisor;
      window_.make_current();
      texture_.upload(f.picture);
      history_.add(glfwGetTime(), f.frame.stats);
      last_ = std::move(f);
      message_.clear();
    } catch (const InputError& e) {
      window_.make_current();
      if (scripted) throw;
      message_ = e.what();
    }
    shown_key_ = key;
  }

  void take_screenshot(bool scripted) {
    const std::string path = std::exchange(state_.screenshot, "");
    attempt(scripted, [&] { write_image(path, window_.read_back()); });
  }

  PanelInputs panel_inputs() const {
    const FrameStats* stats = last_ ? &last_->frame.stats : nullptr;
    return {shown_.opened.volume, shown_.opened.histogram(), history_,      stats,
            window_renderer_,     renderer_.note(),        message_,      shown_.opened.series.steps(),
            step_.read_ms,        step_.prepare_ms,        step_.wait_ms};
  }

  LoadOptions load_;
  int builtin_steps_ = kDefaultBuiltinSteps;
  Shown shown_;
  ViewerState state_;
  std::optional<Script> script_;
  // The renderer makes its own (EGL) context before the window has one on this thread.
  ViewRenderer renderer_;
  ViewerWindow window_;
  std::string window_renderer_;
  FrameTexture texture_;
  StatsHistory history_;
  std::optional<ViewFrame> last_;
  std::string shown_key_, shown_motion_, message_;
  double ms_per_pixel_ = 0;   // measured over the last frames
  double last_divisor_ = 1;   // of the frame on screen: above 1 while the view moved
  std::unique_ptr<StepStream> stream_;  // a time series' steps, read ahead
  std::int64_t shown_step_ = 0;
  StreamedStep step_;  // what the step on screen cost (its volume is in shown_)
  double last_step_time_ = 0;
};

}  // namespace

int run_viewer(const ViewerOptions& o) {
  // Everything that can be checked without a window is, so bad options fail the same way
  // with or without a display.
  std::optional<Script> script;
  if (!o.script.empty()) script.emplace(o.script);
  std::optional<SavedView> file;
  if (!o.view_file.empty()) file = read_view_file(o.view_file);
  const std::string spec = !o.volume_spec.empty()          ? o.volume_spec
                           : file && !file->volume.empty() ? file->volume
                                                           : "builtin:torus";
  const int builtin_size = o.builtin_size ? o.builtin_size : file ? file->builtin_size : 128;
  LoadOptions load = to_load_options(o.volume);
  Shown shown = open_shown(spec, load, builtin_size, o.volume.builtin_steps);
  ViewerState state = initial_state(o, file ? &*file : nullptr, shown);
  warn_empty_surfaces(shown.opened.volume, state.view.surfaces);
  Viewer viewer(o.backend, std::move(script), std::move(load), o.volume.builtin_steps,
                std::move(shown), std::move(state));
  return viewer.run();
}

}  // namespace isocast::cli
