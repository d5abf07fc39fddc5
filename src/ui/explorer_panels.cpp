#include "ui/explorer_panels.h"

#include <imgui.h>

#include <algorithm>

#include "ui/app.h"

namespace qscope::ui {

ExplorerSession& BeginExplorerPanel(PanelContext& ctx) {
  ExplorerSession& s = SessionFor(ctx.app);
  static thread_local int last_frame = -1;
  static thread_local const ExplorerSession* last_session = nullptr;
  const int frame = ImGui::GetFrameCount();
  if (frame != last_frame || last_session != &s) {
    last_frame = frame;
    last_session = &s;
    s.Pull(ctx.app->shared);
    ExplorerState& st = s.state();
    if (st.player_playing && st.player_index >= 0) {
      const int steps = s.trajectory().steps();
      st.player_step = std::min(st.player_step + st.player_speed, steps);
      if (st.player_step >= steps) st.player_playing = false;
      if (ctx.request_frames) ctx.request_frames(2);
    }
    s.Update();
    if (s.Busy() && ctx.request_frames) ctx.request_frames(2);
  }
  return s;
}

void EndExplorerPanel(PanelContext& ctx, ExplorerSession& s) { s.Push(&ctx.app->shared); }

void RecordItem(ExplorerSession& s, const std::string& name, float frame_width) {
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  s.hit_rects[name] = {a.x, a.y, frame_width > 0 ? a.x + frame_width : b.x, b.y};
}

void ProgressLine(const char* label, const SweepStatus& st) {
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

Color ActionColor(int action, bool net) {
  // tab10 blue / orange for the true Q; darker shades for the nets
  if (action == 0) return net ? Color{0.05f, 0.22f, 0.45f, 1} : Color{0.12f, 0.47f, 0.71f, 1};
  return net ? Color{0.60f, 0.25f, 0.0f, 1} : Color{1.0f, 0.50f, 0.05f, 1};
}

}  // namespace qscope::ui
