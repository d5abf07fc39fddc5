// "explorer_cartpole" panel: plays the trajectory from the picked slice point under the chosen
// policy and first action: the cart and pole, the step counter, the action taken, and the
// return so far (discounted, as the Q-value, and undiscounted), with theta and x over time,
// so one can see why two neighbouring angles end so differently.
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "explorer/panels/explorer_panel.h"
#include "plot/plot_widget.h"

namespace qscope::explorer {
namespace {

// Play / pause, the step and speed sliders, the first action; the numbers of step `k`.
void DrawPlayerControls(ExplorerSession& s, ExplorerState& st, const Trajectory& t, float fs) {
  const bool toggle = ImGui::Button(st.player_playing ? "pause" : "play");
  RecordItem(s, "play");
  if (toggle) {
    if (!st.player_playing && st.player_step >= t.steps()) st.player_step = 0;
    st.player_playing = !st.player_playing;
  }
  SameLineOrWrap(LabelledWidth(12 * fs, "step"));
  ImGui::SetNextItemWidth(12 * fs);
  ImGui::SliderInt("step", &st.player_step, 0, t.steps());
  SameLineOrWrap(LabelledWidth(5 * fs, "speed"));
  ImGui::SetNextItemWidth(5 * fs);
  ImGui::SliderInt("speed", &st.player_speed, 1, 20);
  SameLineOrWrap(CheckWidth("left first"));
  int a = st.player_action;
  ImGui::RadioButton("left first", &a, 0);
  SameLineOrWrap(CheckWidth("right first"));
  ImGui::RadioButton("right first", &a, 1);
  if (a != st.player_action) {
    st.player_action = a;
    st.player_step = 0;
  }
}

void DrawStepText(const Trajectory& t, int k) {
  const CartPoleState& x = t.states[k];
  const double disc = k > 0 ? t.discounted[k - 1] : 0, undisc = k > 0 ? t.undiscounted[k - 1] : 0;
  TextFittedF("step %d / %d%s   action %s   return so far %.3f (discounted), %.1f (undiscounted)",
              k, t.steps(), t.terminated ? " (falls)" : " (horizon)",
              k < t.steps() ? (t.actions[k] ? "right" : "left") : "-", disc, undisc);
  TextFittedF("x = %+.4f  x_dot = %+.4f  theta = %+.5f  theta_dot = %+.4f   Q = %.4f", x.x, x.x_dot,
              x.theta, x.theta_dot, t.discounted.back());
}

// The cart and pole of step `k` in the w x h rectangle at p0, with the track's bounds and the
// push of the step.
void DrawCartPole(const Trajectory& t, int k, ImVec2 p0, float w, float h) {
  const CartPoleState& x = t.states[k];
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(p0, ImVec2(p0.x + w, p0.y + h), IM_COL32(255, 255, 255, 255));
  const double world = 2 * kXThreshold + 1.0;  // metres shown
  const float scale = w / static_cast<float>(world);
  const float ground = p0.y + 0.75f * h;
  const float cx = p0.x + w / 2 + static_cast<float>(x.x) * scale;
  const float bound_l = p0.x + w / 2 - static_cast<float>(kXThreshold) * scale;
  const float bound_r = p0.x + w / 2 + static_cast<float>(kXThreshold) * scale;
  dl->AddLine(ImVec2(p0.x, ground), ImVec2(p0.x + w, ground), IM_COL32(0, 0, 0, 255), 1.5f);
  dl->AddLine(ImVec2(bound_l, ground - 0.1f * h), ImVec2(bound_l, ground + 0.05f * h),
              IM_COL32(214, 39, 40, 255), 2);
  dl->AddLine(ImVec2(bound_r, ground - 0.1f * h), ImVec2(bound_r, ground + 0.05f * h),
              IM_COL32(214, 39, 40, 255), 2);
  const float cart_w = 0.5f * scale, cart_h = 0.3f * scale;
  dl->AddRectFilled(ImVec2(cx - cart_w / 2, ground - cart_h), ImVec2(cx + cart_w / 2, ground),
                    IM_COL32(40, 40, 40, 255));
  const float pole = static_cast<float>(2 * kPoleHalfLength) * scale;
  const ImVec2 pivot(cx, ground - cart_h);
  const ImVec2 tip(pivot.x + pole * static_cast<float>(std::sin(x.theta)),
                   pivot.y - pole * static_cast<float>(std::cos(x.theta)));
  dl->AddLine(pivot, tip, IM_COL32(202, 152, 101, 255), std::max(3.0f, 0.1f * scale));
  dl->AddCircleFilled(pivot, 0.04f * scale, IM_COL32(129, 132, 203, 255));
  if (k < t.steps()) {
    // the push of this step
    const float dir = t.actions[k] ? 1.0f : -1.0f;
    const ImVec2 base(cx - dir * cart_w * 0.5f, ground - cart_h / 2);
    dl->AddTriangleFilled(ImVec2(base.x - dir * 0.35f * scale, base.y - 0.08f * scale),
                          ImVec2(base.x - dir * 0.35f * scale, base.y + 0.08f * scale), base,
                          IM_COL32(44, 160, 44, 255));
  }
}

// theta and x / 10 over the episode, the step shown, the angle limits.
plot::PlotSpec EpisodePlot(const Trajectory& t, int k) {
  plot::PlotSpec spec;
  spec.title = "theta and x over the episode";
  spec.x.label = "step";
  plot::Series th =
      plot::MakeSeries(plot::SeriesKind::kLine, "theta", plot::Color{0.12f, 0.47f, 0.71f, 1});
  plot::Series xs =
      plot::MakeSeries(plot::SeriesKind::kLine, "x / 10", plot::Color{0.17f, 0.63f, 0.17f, 1});
  for (size_t j = 0; j < t.states.size(); ++j) {
    th.x.push_back(static_cast<double>(j));
    th.y.push_back(t.states[j].theta);
    xs.x.push_back(static_cast<double>(j));
    xs.y.push_back(t.states[j].x / 10);
  }
  plot::Series now =
      plot::MakeSeries(plot::SeriesKind::kVLine, "", plot::Color{0.84f, 0.15f, 0.16f, 1});
  now.value = k;
  plot::Series lim =
      plot::MakeSeries(plot::SeriesKind::kHLine, "", plot::Color{0.5f, 0.5f, 0.5f, 1});
  lim.value = kThetaThreshold;
  lim.dashed = true;
  plot::Series lim2 = lim;
  lim2.value = -kThetaThreshold;
  spec.series = {th, xs, now, lim, lim2};
  spec.legend_place = plot::LegendPlace::kBestOrOutside;  // the trace stays visible
  return spec;
}

class CartPolePanel final : public ExplorerPanel {
 public:
  using ExplorerPanel::ExplorerPanel;

  std::vector<app::NamedPlot> Plots() const override { return {{"episode", &spec_, &plot_state_}}; }

 protected:
  void DrawPanel(const ExplorerFrame& f) override {
    ExplorerState& st = f.state;
    const Trajectory& t = f.session.trajectory();
    if (st.player_index < 0 || t.steps() == 0) {
      ImGui::TextWrapped(
          "Click a point of the slice (or of a magnifier) to play the episode that starts there "
          "with that first action.");
      return;
    }
    DrawPlayerControls(f.session, st, t, f.font_size);
    const int k = std::clamp(st.player_step, 0, t.steps());
    DrawStepText(t, k);
    // the cart and pole (left half) and theta, x over time (right half)
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    const float w = std::floor(avail.x * 0.45f), h = avail.y;
    DrawCartPole(t, k, p0, w, h);
    const std::string key = f.session.slice().key + std::to_string(st.player_index) +
                            std::to_string(st.player_action) + std::to_string(st.player_level);
    if (plot_key_ != key || plot_step_ != k) {
      plot_key_ = key;
      plot_step_ = k;
      spec_ = EpisodePlot(t, k);
    }
    ImGui::SetCursorScreenPos(ImVec2(p0.x + w + 4, p0.y));
    f.session.plot_layouts["episode"] =
        plot::DrawPlot("episode", spec_, &plot_state_, ImVec2(avail.x - w - 4, h)).layout;
  }

 private:
  plot::PlotSpec spec_;
  plot::PlotState plot_state_;
  std::string plot_key_;
  int plot_step_ = -1;
};

}  // namespace

std::unique_ptr<ExplorerPanel> NewCartPolePanel(ExplorerSession* s) {
  return std::make_unique<CartPolePanel>(s);
}

}  // namespace qscope::explorer
