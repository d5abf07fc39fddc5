// "explorer_performance" panel: iteration-wise policy performance of the run, the paper's
// Fig. 1 (figures::PolicyPerformancePlot in the screen look: mean return per iteration, share
// of episodes reaching the step cap as crosses, successful iterations marked), with the picked
// iteration i as a red line: click a point, drag the slider, or press the left/right arrows.
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "explorer/panels/explorer_panel.h"
#include "figures/paper_figures.h"
#include "plot/plot_widget.h"

namespace qscope::explorer {
namespace {

// The picked iteration: arrow buttons, slider, and the arrow keys when no widget takes keys.
void DrawIterationPicker(const ExplorerFrame& f) {
  int& it = f.state.iteration;
  const int n = f.run.num_iterations();
  if (ImGui::ArrowButton("##prev", ImGuiDir_Left)) it = std::max(0, it - 1);
  RecordItem(f.session, "iteration_prev");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(16 * f.font_size);
  ImGui::SliderInt("##iteration", &it, 0, n - 1, "iteration i = %d");  // light grab: Draw()
  RecordItem(f.session, "iteration_slider");
  ImGui::SameLine();
  if (ImGui::ArrowButton("##next", ImGuiDir_Right)) it = std::min(n - 1, it + 1);
  RecordItem(f.session, "iteration_next");
  if (!ImGui::IsAnyItemActive() && !ImGui::GetIO().WantTextInput) {
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_LeftArrow))) it = std::max(0, it - 1);
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_RightArrow))) it = std::min(n - 1, it + 1);
  }
  const EvaluationSummary& e = f.run.evals[it];
  ImGui::SameLine();
  TextFittedF("pi_%d: mean return %.1f, %.1f%% reach %d steps%s", it, e.mean_return,
              100 * e.fraction_full, e.max_steps, e.successful ? "  (successful)" : "");
}

class PerformancePanel final : public ExplorerPanel {
 public:
  using ExplorerPanel::ExplorerPanel;

  std::vector<app::NamedPlot> Plots() const override {
    return {{"performance", &spec_, &session_.state().perf_plot}};
  }

 protected:
  void DrawPanel(const ExplorerFrame& f) override {
    const int n = f.run.num_iterations();
    if (n == 0) {
      ImGui::TextWrapped(
          "No run loaded: the true Q-values of the simple policies (always-left, "
          "anti-angle) only. Open a run with `qscope explore --run DIR`.");
      return;
    }
    DrawIterationPicker(f);
    ExplorerState& st = f.state;
    if (!built_ || built_dir_ != f.run.dir || built_n_ != n || built_iteration_ != st.iteration)
      Build(f.run, st.iteration);
    const plot::PlotResult r =
        plot::DrawPlot("performance", spec_, &st.perf_plot, ImGui::GetContentRegionAvail());
    f.session.plot_layouts["performance"] = r.layout;
    if (PlotClicked(r.hovered)) {
      const double x = r.layout.xm.FromPixel(ImGui::GetIO().MousePos.x);
      st.iteration = std::clamp(static_cast<int>(std::lround(x)), 0, n - 1);
    }
  }

 private:
  // Fig. 1 of the run, and the picked iteration.
  void Build(const RunData& run, int iteration) {
    built_ = true;
    built_dir_ = run.dir;
    built_n_ = run.num_iterations();
    built_iteration_ = iteration;
    spec_ = figures::PolicyPerformancePlot(
        figures::IterationSeriesOf(run.algorithm, run.evals),
        "Policy performance per iteration (" + run.algorithm + ")", figures::Look::kScreen);
    spec_.legend_place = plot::LegendPlace::kBestOrOutside;  // every iteration's point visible
    spec_.series.push_back(PickedIterationLine(iteration));
  }

  plot::PlotSpec spec_;
  bool built_ = false;
  std::string built_dir_;
  int built_n_ = -1, built_iteration_ = -1;
};

}  // namespace

std::unique_ptr<ExplorerPanel> NewPerformancePanel(ExplorerSession* s) {
  return std::make_unique<PerformancePanel>(s);
}

}  // namespace qscope::explorer
