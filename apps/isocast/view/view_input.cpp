#include "view_input.h"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>

namespace isocast::cli {
namespace {

constexpr double kDegreesPerPixel = 0.4;
constexpr double kZoomPerNotch = 1.1;

}  // namespace

void reset_camera(ViewerState& state) {
  CameraParams& c = state.view.camera;
  const int w = c.width, h = c.height;
  c = state.home;
  c.width = w;
  c.height = h;
}

void handle_view_input(ViewerState& state) {
  const ImGuiIO& io = ImGui::GetIO();
  CameraParams& c = state.view.camera;
  if (!io.WantCaptureMouse) {
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Left, 0)) {
      // Dragging right turns the volume right: the viewer moves the other way round it.
      c.azimuth_deg = std::fmod(c.azimuth_deg - kDegreesPerPixel * io.MouseDelta.x, 360.0);
      c.elevation_deg =
          std::clamp(c.elevation_deg + kDegreesPerPixel * io.MouseDelta.y, -90.0, 90.0);
    }
    if (io.MouseWheel != 0)
      c.zoom = std::clamp(c.zoom * std::pow(kZoomPerNotch, io.MouseWheel), 0.01, 1000.0);
  }
  if (io.WantCaptureKeyboard) return;
  if (ImGui::IsKeyPressed(GLFW_KEY_R, false)) reset_camera(state);
  const ViewPreset presets[] = {ViewPreset::Anterior, ViewPreset::Posterior, ViewPreset::Left,
                                ViewPreset::Right,    ViewPreset::Superior,  ViewPreset::Inferior};
  for (int i = 0; i < 6; ++i)
    if (ImGui::IsKeyPressed(GLFW_KEY_1 + i, false)) c.apply(presets[i]);
  if (ImGui::IsKeyPressed(GLFW_KEY_H, false)) state.panels = !state.panels;
  if (ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false)) state.quit = true;
}

}  // namespace isocast::cli
