#include "panels.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cfloat>
#include <cstdio>

#include "histogram_slider.h"
#include "isocast/builtin.h"
#include "view_input.h"

namespace isocast::cli {
namespace {

void volume_section(ViewerState& state, const PanelInputs& in) {
  const auto& d = in.volume.dims();
  ImGui::TextWrapped("%s", in.volume.source.c_str());
  ImGui::Text("%lld x %lld x %lld, values %.4g .. %.4g", static_cast<long long>(d[0]),
              static_cast<long long>(d[1]), static_cast<long long>(d[2]), in.histogram.min,
              in.histogram.max);
  if (ImGui::BeginCombo("built-in", "open a built-in...")) {
    for (const std::string& name : builtin_names())
      if (ImGui::Selectable(name.c_str())) state.open_volume = "builtin:" + name;
    ImGui::EndCombo();
  }
  ImGui::InputText("file", &state.volume_path);
  ImGui::SameLine();
  if (ImGui::Button("open")) state.open_volume = state.volume_path;
}

void surfaces_section(ViewerState& state, const PanelInputs& in) {
  std::vector<Surface>& surfaces = state.view.surfaces;
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    Surface& s = surfaces[i];
    ImGui::PushID(int(i));
    ImGui::Separator();
    histogram_slider("isovalue", s.value, in.histogram);
    float rgb[3] = {s.color.r, s.color.g, s.color.b};
    if (ImGui::ColorEdit3("colour", rgb)) s.color = {rgb[0], rgb[1], rgb[2], s.color.a};
    ImGui::SliderFloat("opacity", &s.color.a, 0.01f, 1.0f, "%.2f");
    ImGui::BeginDisabled(surfaces.size() == 1);
    const bool remove = ImGui::Button("remove");
    ImGui::EndDisabled();
    ImGui::PopID();
    if (remove) {
      surfaces.erase(surfaces.begin() + std::ptrdiff_t(i));
      return;
    }
  }
  ImGui::Separator();
  if (ImGui::Button("add a surface")) {
    // At the median value, translucent, so that it does not hide the ones already there.
    surfaces.push_back({in.histogram.percentile(0.5), {0.5f, 0.7f, 1.0f, 0.4f}});
  }
}

void method_section(ViewerState& state) {
  SavedView& v = state.view;
  int method = v.method == Method::TwoPass;
  ImGui::RadioButton("baseline", &method, 0);
  ImGui::SameLine();
  ImGui::RadioButton("two-pass", &method, 1);
  v.method = method ? Method::TwoPass : Method::Baseline;
  ImGui::BeginDisabled(v.method == Method::Baseline);
  bool automatic = v.n == 0;
  if (ImGui::Checkbox("n auto", &automatic)) v.n = automatic ? 0 : RenderSettings{}.n;
  if (!automatic) {
    ImGui::SameLine();
    ImGui::SliderInt("n", &v.n, 1, 16, "%d", ImGuiSliderFlags_AlwaysClamp);
  }
  ImGui::Checkbox("certify (the baseline's image, bit for bit)", &v.certify);
  ImGui::BeginDisabled(v.certify);  // certified two-pass needs no growth
  ImGui::Checkbox("growth", &v.growth);
  ImGui::EndDisabled();
  ImGui::EndDisabled();
  bool exact = v.intersect == Intersect::Exact;
  ImGui::Checkbox("exact intersection (the true surface, per voxel cell)", &exact);
  v.intersect = exact ? Intersect::Exact : Intersect::Sampled;
  bool skip = v.skip == SkipMode::MinMax;
  ImGui::Checkbox("skip empty space (min-max pyramid, the same image)", &skip);
  v.skip = skip ? SkipMode::MinMax : SkipMode::None;
  const char* current = overlay_label(state.overlay);
  if (ImGui::BeginCombo("overlay", current)) {
    for (Overlay o : kOverlays)
      if (ImGui::Selectable(overlay_label(o), o == state.overlay)) state.overlay = o;
    ImGui::EndCombo();
  }
  const char* scales[] = {"full", "1/2", "1/3", "1/4"};
  ImGui::SliderInt("resolution", &state.render_scale, 1, 4, scales[state.render_scale - 1],
                   ImGuiSliderFlags_AlwaysClamp);
  ImGui::Checkbox("render every frame", &state.continuous);
}

void camera_section(ViewerState& state) {
  CameraParams& c = state.view.camera;
  ImGui::DragScalar("azimuth", ImGuiDataType_Double, &c.azimuth_deg, 0.5f);
  const double el_lo = -90, el_hi = 90, zoom_lo = 0.01, zoom_hi = 1000, fov_lo = 1, fov_hi = 170;
  ImGui::DragScalar("elevation", ImGuiDataType_Double, &c.elevation_deg, 0.5f, &el_lo, &el_hi);
  ImGui::DragScalar("zoom", ImGuiDataType_Double, &c.zoom, 0.01f, &zoom_lo, &zoom_hi, "%.3f");
  ImGui::DragScalar("fov", ImGuiDataType_Double, &c.fov_deg, 0.2f, &fov_lo, &fov_hi, "%.1f");
  ImGui::Checkbox("orthographic", &c.orthographic);
  if (ImGui::Button("reset view (R)")) reset_camera(state);
  ImGui::TextDisabled("drag: orbit, scroll: zoom, 1-6: presets, H: panels");
}

void files_section(ViewerState& state) {
  ImGui::SetNextItemWidth(-FLT_MIN);
  ImGui::InputText("##shot", &state.screenshot_path);
  if (ImGui::Button("screenshot (the frame, no panels)")) state.screenshot = state.screenshot_path;
  ImGui::SetNextItemWidth(-FLT_MIN);
  ImGui::InputText("##view", &state.view_path);
  if (ImGui::Button("save view")) state.save_view = state.view_path;
  ImGui::SameLine();
  if (ImGui::Button("load")) state.load_view = state.view_path;
}

void plot(const char* label, const std::vector<float>& values, const char* format) {
  char overlay[64] = "";
  if (!values.empty()) std::snprintf(overlay, sizeof overlay, format, double(values.back()));
  ImGui::PlotLines(label, values.data(), int(values.size()), 0, overlay, 0.0f, FLT_MAX,
                   ImVec2(0, 40));
}

void frame_section(const PanelInputs& in) {
  if (!in.backend_note.empty()) ImGui::TextWrapped("%s", in.backend_note.c_str());
  if (const FrameStats* s = in.last) {
    ImGui::TextWrapped("renderer: %s",
                       s->backend == Backend::Cpu
                           ? ("cpu, " + std::to_string(s->threads) + " threads").c_str()
                           : s->renderer.c_str());
    ImGui::TextWrapped("%dx%d %s n=%d: %.1f ms (pass 1 %.1f, pass 2 %.1f, growth %.1f)", s->width,
                       s->height, method_name(s->method), s->n, s->time_ms, s->pass1.time_ms,
                       s->pass2.time_ms, s->growth.time_ms);
    if (s->growth.rounds > 0)
      ImGui::Text("growth: %llu pixels found in %d rounds",
                  static_cast<unsigned long long>(s->growth.hits), s->growth.rounds);
    if (s->skip == SkipMode::MinMax)
      ImGui::Text("skipping: %.3g cells visited, pyramid %.1f KiB%s", double(s->skip_cells_visited),
                  double(s->skip_bytes) / 1024.0, s->skip_build_ms > 0 ? " (built this frame)" : "");
    ImGui::Text("%s: %.3g voxel reads, %.2f per pixel", intersect_name(s->intersect),
                double(s->voxel_reads()), double(s->voxel_reads()) / (double(s->width) * s->height));
    if (s->analysis)
      ImGui::TextWrapped("S = %.2e (lone %llu, tooth %llu), next n %d", s->analysis->aux.s,
                         static_cast<unsigned long long>(s->analysis->aux.lone),
                         static_cast<unsigned long long>(s->analysis->aux.tooth), s->next_n);
  }
  ImGui::TextWrapped("window: %s", in.window_renderer.c_str());
  if (in.last && in.last->comparison) {
    const Fidelity& f = in.last->comparison->fidelity;
    ImGui::TextWrapped(
        "vs baseline: %llu wrong pixels (%llu hit/miss, %llu layer, %llu too deep, %llu colour), "
        "PSNR %.1f dB",
        static_cast<unsigned long long>(f.wrong_pixels),
        static_cast<unsigned long long>(f.hit_miss_mismatch),
        static_cast<unsigned long long>(f.layer_mismatch),
        static_cast<unsigned long long>(f.depth_mismatch),
        static_cast<unsigned long long>(f.pixels_over_2), f.psnr_db);
  }
  const StatsHistory& h = in.history;
  using E = StatsHistory::Entry;
  ImGui::Text("the last %.0f s of rendered frames:", h.seconds());
  plot("frame ms", h.series(&E::time_ms), "%.1f ms");
  plot("pass 1 ms", h.series(&E::pass1_ms), "%.1f ms");
  plot("pass 2 ms", h.series(&E::pass2_ms), "%.1f ms");
  plot("samples", h.series(&E::samples), "%.3g");
  plot("n", h.series(&E::n), "%.0f");
  plot("S", h.series(&E::s), "%.2e");
}

// Play, pause and scrub a time series; the steps are read ahead on the reading thread.
void time_section(ViewerState& state, const PanelInputs& in) {
  ImGui::Checkbox("play", &state.playing);
  ImGui::SameLine();
  ImGui::SliderFloat("steps/s", &state.play_fps, 1, 60, "%.0f", ImGuiSliderFlags_AlwaysClamp);
  int step = int(state.time_step);
  if (ImGui::SliderInt("step", &step, 0, int(in.time_steps - 1), "%d",
                       ImGuiSliderFlags_AlwaysClamp))
    state.time_step = step;
  ImGui::Text("step %lld of %lld: read %.1f ms, pyramid %.1f ms (reading thread), waited %.1f ms",
              static_cast<long long>(state.time_step), static_cast<long long>(in.time_steps),
              in.step_read_ms, in.step_pyramid_ms, in.step_wait_ms);
}

}  // namespace

void draw_panels(ViewerState& state, const PanelInputs& in) {
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  const float width = 360, margin = 8;
  ImGui::SetNextWindowPos(ImVec2(margin, margin), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(width, display.y - 2 * margin), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowBgAlpha(0.8f);
  ImGui::Begin("isocast");
  if (!in.message.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "%s", in.message.c_str());
  if (ImGui::CollapsingHeader("volume")) volume_section(state, in);
  if (in.time_steps > 1 && ImGui::CollapsingHeader("time", ImGuiTreeNodeFlags_DefaultOpen))
    time_section(state, in);
  if (ImGui::CollapsingHeader("isosurfaces", ImGuiTreeNodeFlags_DefaultOpen))
    surfaces_section(state, in);
  if (ImGui::CollapsingHeader("method", ImGuiTreeNodeFlags_DefaultOpen)) method_section(state);
  if (ImGui::CollapsingHeader("camera")) camera_section(state);
  if (ImGui::CollapsingHeader("files", ImGuiTreeNodeFlags_DefaultOpen)) files_section(state);
  ImGui::End();

  // The live figures in a window of their own, on the right.
  ImGui::SetNextWindowPos(ImVec2(display.x - width - margin, margin), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(width, 0), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowBgAlpha(0.8f);
  ImGui::Begin("frame");
  frame_section(in);
  ImGui::End();
}

}  // namespace isocast::cli
