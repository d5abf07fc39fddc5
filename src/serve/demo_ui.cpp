#include "serve/demo_ui.h"

#include <imgui.h>

#include <cstring>

namespace qscope::serve {

void DrawDemo(DemoState& state) {
  const ImGuiIO& io = ImGui::GetIO();
  const float w = io.DisplaySize.x, h = io.DisplaySize.y;
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(io.DisplaySize);
  ImGui::Begin("qscope serve demo", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus);
  ImGui::Text("qscope serve --demo: %.0fx%.0f, clicks %d, value %.3f", w, h, state.clicks.load(),
              state.value.load());
  const float fh = ImGui::GetFrameHeight();

  // button: 0.3 W wide, 3 frame heights tall, centred on (0.25 W, 0.30 H)
  ImGui::SetCursorScreenPos(ImVec2(0.10f * w, 0.30f * h - 1.5f * fh));
  if (ImGui::Button("Click me", ImVec2(0.30f * w, 3 * fh))) state.clicks.fetch_add(1);

  // text field right of the button
  ImGui::SetCursorScreenPos(ImVec2(0.55f * w, 0.30f * h - 0.5f * fh));
  ImGui::SetNextItemWidth(0.35f * w);
  if (ImGui::InputText("##text", state.text, sizeof state.text)) {
    state.text_chars = static_cast<int>(std::strlen(state.text));
  }

  // slider: frame from 0.10 W to 0.90 W, centre line at 0.50 H; no grab padding surprises: the
  // value follows the pointer across the frame (ImGui keeps a small grab inset at both ends)
  ImGui::SetCursorScreenPos(ImVec2(0.10f * w, 0.50f * h - 0.5f * fh));
  ImGui::SetNextItemWidth(0.80f * w);
  float v = state.value.load();
  if (ImGui::SliderFloat("##value", &v, 0.0f, 1.0f, "value %.3f")) state.value = v;

  // bar: its length shows the value
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 a(0.10f * w, 0.65f * h), b(0.90f * w, 0.75f * h);
  dl->AddRectFilled(a, b, IM_COL32(220, 220, 220, 255));
  dl->AddRectFilled(a, ImVec2(a.x + (b.x - a.x) * state.value.load(), b.y),
                    IM_COL32(40, 110, 200, 255));
  ImGui::End();
}

ServeApp MakeDemoApp(DemoState& state) {
  ServeApp app;
  app.draw = [&state] { DrawDemo(state); };
  return app;
}

}  // namespace qscope::serve
