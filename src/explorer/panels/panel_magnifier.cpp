// "explorer_magnifier" panel: nested magnifiers of the slice. Level 0 shows the window of the
// orange rectangle on the slice, re-sampled at full resolution inside it (not pixel-zoomed);
// each level has its own rectangle driving the next, so the structure can be followed down
// several decades. "Find discontinuities" lists the largest jumps between neighbouring points
// of the deepest level (or the slice) and a click on one centres the next level on it.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "explorer/panels/explorer_panel.h"
#include "explorer/panels/slice_plot.h"
#include "plot/plot_widget.h"

namespace qscope::explorer {
namespace {

constexpr int kShownLevels = 2;  // the deepest levels drawn side by side

// Find discontinuities, magnify / nest deeper, up one level, points per window.
void DrawControls(ExplorerSession& s, ExplorerState& st, float fs) {
  const int levels = static_cast<int>(st.magnifiers.size());
  const int find_level = levels - 1;  // the deepest level, -1 = the slice itself
  const bool find = ImGui::Button("find discontinuities");
  RecordItem(s, "find_discontinuities");
  if (find) {
    s.jumps = s.FindJumps(find_level, 8);
    s.jumps_level = find_level;
  }
  SameLineOrWrap(ButtonWidth(levels == 0 ? "magnify" : "nest deeper"));
  if (ImGui::Button(levels == 0 ? "magnify" : "nest deeper")) {
    const plot::Range parent = levels == 0 ? plot::Range{st.slice.lo, st.slice.hi}
                                           : st.magnifiers[levels - 1].plot.limits.x;
    SetMagnifierWindow(&st, levels, WindowAround(0.5 * (parent.lo + parent.hi), parent, 0.1));
  }
  if (levels > 0) SameLineOrWrap(ButtonWidth("up one level"));
  if (levels > 0 && ImGui::Button("up one level")) {
    st.magnifiers.pop_back();
    if (st.magnifiers.empty()) {
      st.slice_plot.magnifier = false;
    } else {
      st.magnifiers.back().plot.magnifier = false;
    }
    if (st.player_level >= static_cast<int>(st.magnifiers.size())) st.player_index = -1;
  }
  SameLineOrWrap(LabelledWidth(7 * fs, "points per window"));
  ImGui::SetNextItemWidth(7 * fs);
  int pts = st.magnifier_points;
  if (ImGui::InputInt("points per window", &pts, 500, 2000, ImGuiInputTextFlags_EnterReturnsTrue)) {
    st.magnifier_points = std::clamp(pts, 2, 200000);
  }
}

// The jumps last found; a click on one magnifies there (one level below the list's view).
void DrawJumpList(ExplorerSession& s) {
  if (s.jumps.empty()) return;
  const std::string where =
      s.jumps_level < 0 ? "the slice" : "level " + std::to_string(s.jumps_level);
  TextFittedF("largest jumps in %s (click: magnify there):", where.c_str());
  // in a scrolling area of its own, at most 3.5 rows or a third of the panel: the plots
  // below keep their place
  const float row_h = ImGui::GetTextLineHeightWithSpacing();
  const float height =
      std::min(static_cast<float>(s.jumps.size()) * row_h,
               std::max(row_h, std::min(3.5f * row_h, ImGui::GetContentRegionAvail().y / 3)));
  ImGui::BeginChild("jumps", ImVec2(0, height), false);
  for (size_t j = 0; j < s.jumps.size(); ++j) {
    const SliceJump& jp = s.jumps[j];
    char row[160];
    std::snprintf(row, sizeof row, "%zu: dQ = %.3g  %s in [%.7g, %.7g]", j + 1, jp.size,
                  jp.action == 0 ? "left " : "right", jp.x0, jp.x1);
    const bool picked = ImGui::Selectable(row);
    RecordItem(s, "jump" + std::to_string(j));
    if (picked) {
      s.MagnifyJump(s.jumps_level, jp, 0.02);
      s.jumps.clear();
      break;
    }
  }
  ImGui::EndChild();
}

// What a magnifier's data depend on besides its window: when these change, its y range is
// fitted again (a y range kept from other data can leave the plot blank).
std::string DataKey(const ExplorerState& st) {
  const PolicyChoice& p = st.policy;
  const CartPoleState& x = st.slice.fixed;
  char key[320];
  std::snprintf(key, sizeof key, "%d|%d|%.17g|%d|%llu|%d|%.17g|%d|%.17g|%.17g|%.17g|%.17g|%d%d",
                st.iteration, static_cast<int>(p.kind), p.epsilon, p.samples,
                static_cast<unsigned long long>(p.seed), st.horizon, st.gamma,
                static_cast<int>(st.slice.sweep), x.x, x.x_dot, x.theta, x.theta_dot,
                st.show_fitted, st.show_current_net);
  return key;
}

// The y values a level shows inside its window: the true Q dots, the error band and the nets'
// curves (a range fitted to the dots alone can leave a net's curve outside the plot).
std::vector<double> ShownYs(const plot::PlotSpec& spec, const plot::PlotState& ps) {
  std::vector<double> ys;
  for (const plot::Series& s : spec.series) {
    if (!s.name.empty() && ps.hidden.count(s.name)) continue;
    if (s.kind != plot::SeriesKind::kLine && s.kind != plot::SeriesKind::kScatter &&
        s.kind != plot::SeriesKind::kBand)
      continue;
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!(s.x[i] >= ps.limits.x.lo && s.x[i] <= ps.limits.x.hi)) continue;
      ys.push_back(s.y[i]);
      if (s.kind == plot::SeriesKind::kBand && i < s.y2.size()) ys.push_back(s.y2[i]);
    }
  }
  return ys;
}

// A new window has no y range yet: fit it to what it shows once the data arrive (and show it on
// the parent's rectangle).
void FitYIfNeeded(const SliceView& v, const plot::PlotSpec& spec, MagnifierLevel* level,
                  plot::PlotState* parent) {
  plot::PlotState* ps = &level->plot;
  if (!level->fit_y || v.stale || v.curves.xs.empty() || v.spec.lo != ps->limits.x.lo ||
      v.spec.hi != ps->limits.x.hi) {
    return;
  }
  level->fit_y = !(v.shown && v.shown->full);  // refit once more when all points are in
  ps->limits.y = plot::FitRange(ShownYs(spec, *ps), plot::AxisScale::kLinear, 0.08);
  ps->auto_fit = false;
  plot::SyncMagnifier(parent, ps, false, true);
}

class MagnifierPanel final : public ExplorerPanel {
 public:
  using ExplorerPanel::ExplorerPanel;

  std::vector<app::NamedPlot> Plots() const override {
    std::vector<app::NamedPlot> out;
    const auto& m = session_.state().magnifiers;
    for (size_t k = 0; k < plots_.size() && k < m.size(); ++k) {
      out.push_back({"level" + std::to_string(k), &plots_[k].spec, &m[k].plot});
    }
    return out;
  }

 protected:
  void DrawPanel(const ExplorerFrame& f) override {
    DrawControls(f.session, f.state, f.font_size);
    DrawJumpList(f.session);
    const int levels = static_cast<int>(f.state.magnifiers.size());
    if (levels == 0) {
      ImGui::TextWrapped(
          "No magnifier: press \"magnify\", tick \"magnifier\" on the slice, or find "
          "discontinuities and click one.");
      return;
    }
    // the deepest levels, side by side
    const int first = std::max(0, levels - kShownLevels);
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    const float w = std::floor(avail.x / (levels - first));
    plots_.resize(levels);
    keys_.resize(levels);
    data_keys_.resize(levels);
    const int views = static_cast<int>(f.session.magnifier_views().size());
    for (int k = first; k < levels && k < views; ++k) {
      DrawLevel(f, k, ImVec2(origin.x + (k - first) * w, origin.y), ImVec2(w, avail.y));
    }
  }

 private:
  // Magnifier level k in the rectangle at `pos` of `size`: its plot (rebuilt when its inputs
  // changed), its progress, the links to the parent's and the child's rectangles, clicks.
  void DrawLevel(const ExplorerFrame& f, int k, ImVec2 pos, ImVec2 size) {
    ExplorerState& st = f.state;
    const int levels = static_cast<int>(st.magnifiers.size());
    const SliceView& v = f.session.magnifier_views()[k];
    plot::PlotState& ps = st.magnifiers[k].plot;
    plot::PlotState& parent = k == 0 ? st.slice_plot : st.magnifiers[k - 1].plot;
    ps.magnifier = k + 1 < levels;
    // the first sight keeps the y range a scene gave; a change of the data fits it again
    const std::string data_key = DataKey(st);
    if (!data_keys_[k].empty() && data_keys_[k] != data_key) st.magnifiers[k].fit_y = true;
    data_keys_[k] = data_key;
    const bool stochastic = st.policy.kind == PolicyKind::kEpsilonGreedy;
    double player_x = std::numeric_limits<double>::quiet_NaN();
    if (st.player_level == k && st.player_index >= 0 && st.player_index < v.spec.points) {
      player_x = Linspace(v.spec.lo, v.spec.hi, v.spec.points)[st.player_index];
    }
    const std::string key = std::to_string(v.version) + "|" + std::to_string(st.show_fitted) +
                            std::to_string(st.show_current_net) + std::to_string(stochastic) +
                            std::to_string(player_x);
    if (key != keys_[k]) {
      keys_[k] = key;
      char title[128];
      std::snprintf(title, sizeof title, "Level %d: width %.3g (%d points)", k,
                    v.spec.hi - v.spec.lo, v.spec.points);
      plots_[k] = BuildSlicePlot(st, v, title, stochastic, player_x);
    }
    FitYIfNeeded(v, plots_[k].spec, &st.magnifiers[k], &parent);
    const float fs = f.font_size;
    ImGui::SetCursorScreenPos(pos);
    ImGui::PushID(k);
    const plot::PlotResult r =
        plot::DrawPlot("magnified", plots_[k].spec, &ps, ImVec2(size.x, size.y - 1.4f * fs));
    f.session.plot_layouts["mag" + std::to_string(k)] = r.layout;
    ImGui::SetCursorScreenPos(ImVec2(pos.x + 4, pos.y + size.y - 1.3f * fs));
    ProgressLine("re-sampled", v.status);
    ImGui::PopID();
    if (r.view_changed) plot::SyncMagnifier(&parent, &ps, false, true);
    if (r.magnifier_changed && k + 1 < levels)
      plot::SyncMagnifier(&ps, &st.magnifiers[k + 1].plot, true, false);
    if (PlotClicked(r.hovered)) PlayHoveredPoint(plots_[k], v, r, k, &st);
  }

  std::vector<figures::QSliceFigure> plots_;
  std::vector<std::string> keys_;
  std::vector<std::string> data_keys_;  // DataKey the level's y range was fitted for
};

}  // namespace

std::unique_ptr<ExplorerPanel> NewMagnifierPanel(ExplorerSession* s) {
  return std::make_unique<MagnifierPanel>(s);
}

}  // namespace qscope::explorer
