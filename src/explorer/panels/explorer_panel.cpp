#include "explorer/panels/explorer_panel.h"

#include <imgui.h>

#include <cstdarg>
#include <cstdio>

#include "plot/plot_layout.h"

namespace qscope::explorer {

void ExplorerPanel::Draw(app::PanelContext&) {
  // light slider grabs: the value under a grab stays readable (fields narrowed to fit small
  // windows put the grab over the digits)
  ImVec4 grab = ImGui::GetStyleColorVec4(ImGuiCol_SliderGrab);
  grab.w *= 0.45f;
  ImGui::PushStyleColor(ImGuiCol_SliderGrab, grab);
  // a change made by a panel drawn earlier in this frame (the iteration arrows) shows in this
  // frame's later panels, not one frame late (the views are refreshed; cheap when unchanged)
  session_.Update();
  DrawPanel({session_, session_.state(), session_.run(), ImGui::GetFontSize()});
  ImGui::PopStyleColor();
}

void AddExplorerPanels(app::PanelTypes* types, ExplorerSession* session) {
  const struct {
    const char* type;
    std::unique_ptr<ExplorerPanel> (*make)(ExplorerSession*);
  } kPanels[] = {
      {"explorer_cartpole", NewCartPolePanel}, {"explorer_magnifier", NewMagnifierPanel},
      {"explorer_map", NewMapPanel},           {"explorer_performance", NewPerformancePanel},
      {"explorer_policy", NewPolicyPanel},     {"explorer_retrain", NewRetrainPanel},
      {"explorer_slice", NewSlicePanel}};
  for (const auto& p : kPanels) {
    types->Add(p.type,
               [make = p.make, session]() -> std::unique_ptr<app::Panel> { return make(session); });
  }
}

void RecordItem(ExplorerSession& s, const std::string& name, float frame_width) {
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  s.hit_rects[name] = {a.x, a.y, frame_width > 0 ? a.x + frame_width : b.x, b.y};
}

void TextFitted(const std::string& text) {
  const std::string shown =
      plot::EllipsizeText(text, ImGui::GetContentRegionAvail().x,
                          [](const std::string& t) { return ImGui::CalcTextSize(t.c_str()).x; });
  ImGui::TextUnformatted(shown.empty() ? "..." : shown.c_str());
  if (shown != text && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text.c_str());
}

void SameLineOrWrap(float next_width) {
  const ImGuiStyle& style = ImGui::GetStyle();
  const float right = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
  if (ImGui::GetItemRectMax().x + style.ItemSpacing.x + next_width <= right) ImGui::SameLine();
}

float CheckWidth(const char* label) {
  return ImGui::GetFrameHeight() + ImGui::GetStyle().ItemInnerSpacing.x +
         ImGui::CalcTextSize(label, nullptr, true).x;
}

float ButtonWidth(const char* label) {
  return ImGui::CalcTextSize(label, nullptr, true).x + 2 * ImGui::GetStyle().FramePadding.x;
}

float LabelledWidth(float frame_width, const char* label) {
  const float text = ImGui::CalcTextSize(label, nullptr, true).x;
  return frame_width + (text > 0 ? ImGui::GetStyle().ItemInnerSpacing.x + text : 0);
}

void TextFittedF(const char* format, ...) {
  char text[1024];
  va_list args;
  va_start(args, format);
  std::vsnprintf(text, sizeof text, format, args);
  va_end(args);
  TextFitted(text);
}

void ProgressLine(const char* label, const SweepStatus& st) {
  if (!st.error.empty()) {
    ImGui::TextDisabled("%s: failed: %s", label, st.error.c_str());
    return;
  }
  if (!st.result && !st.busy) {
    ImGui::TextDisabled("%s: -", label);
    return;
  }
  if (st.busy) {
    ImGui::Text("%s: %3.0f%% %s", label, 100 * st.progress,
                st.result ? "(refining)" : "(computing coarse pass)");
  } else if (st.from_cache) {
    ImGui::Text("%s: done (from cache)", label);
  } else if (st.result) {
    ImGui::Text("%s: done, %zu points", label, st.result->indices.size());
  }
}

bool PlotClicked(bool hovered) {
  const ImGuiIO& io = ImGui::GetIO();
  return hovered && ImGui::IsMouseReleased(0) && io.MouseDragMaxDistanceSqr[0] < 9.0f;
}

plot::Series PickedIterationLine(int iteration) {
  plot::Series pick =
      plot::MakeSeries(plot::SeriesKind::kVLine, "", plot::Color{0.84f, 0.15f, 0.16f, 1});
  pick.value = iteration;
  pick.dashed = true;
  return pick;
}

bool StateVariableCombo(const char* label, StateVariable* v, float width) {
  const char* names[] = {"x", "x_dot", "theta", "theta_dot"};
  int i = static_cast<int>(*v);
  ImGui::SetNextItemWidth(width);
  if (ImGui::Combo(label, &i, names, 4)) {
    *v = static_cast<StateVariable>(i);
    return true;
  }
  return false;
}

}  // namespace qscope::explorer
