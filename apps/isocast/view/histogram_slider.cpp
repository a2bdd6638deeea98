#include "histogram_slider.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>

namespace isocast::cli {

bool histogram_slider(const char* label, double& value, const Histogram& h) {
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const float width = ImGui::CalcItemWidth();
  const ImVec2 top_left = ImGui::GetCursorScreenPos();
  // The slider on top (channel 1) with a see-through frame; the bars behind it (channel 0).
  draw->ChannelsSplit(2);
  draw->ChannelsSetCurrent(1);
  ImGui::PushStyleColor(ImGuiCol_FrameBg, IM_COL32(0, 0, 0, 0));
  ImGui::PushStyleColor(ImGuiCol_FrameBgHovered, IM_COL32(255, 255, 255, 20));
  ImGui::PushStyleColor(ImGuiCol_FrameBgActive, IM_COL32(255, 255, 255, 40));
  ImGui::PushStyleVar(ImGuiStyleVar_FramePadding,
                      ImVec2(ImGui::GetStyle().FramePadding.x, ImGui::GetFontSize()));
  const double lo = h.min, hi = h.max > h.min ? h.max : h.min + 1;
  const bool changed = ImGui::SliderScalar(label, ImGuiDataType_Double, &value, &lo, &hi, "%.4g");
  ImGui::PopStyleVar();
  ImGui::PopStyleColor(3);
  const float height = ImGui::GetItemRectMax().y - top_left.y;

  draw->ChannelsSetCurrent(0);
  draw->AddRectFilled(top_left, ImVec2(top_left.x + width, top_left.y + height),
                      IM_COL32(30, 34, 44, 255));
  std::uint64_t peak = 0;
  for (std::uint64_t c : h.counts) peak = std::max(peak, c);
  if (peak > 0 && !h.counts.empty()) {
    const double scale = 1.0 / std::log1p(double(peak));
    const float bar = width / float(h.counts.size());
    for (std::size_t i = 0; i < h.counts.size(); ++i) {
      if (!h.counts[i]) continue;
      const float frac = float(std::log1p(double(h.counts[i])) * scale);
      const float x = top_left.x + bar * float(i);
      draw->AddRectFilled(ImVec2(x, top_left.y + height * (1 - frac)),
                          ImVec2(x + std::max(bar, 1.0f), top_left.y + height),
                          IM_COL32(90, 110, 150, 255));
    }
  }
  draw->ChannelsMerge();
  return changed;
}

}  // namespace isocast::cli
