// "explorer_retrain" panel: the paper's Fig. 2 for the run (figures::RetrainPlot in the screen
// look): per iteration, box plots of the mean returns of the policies retrained on that
// iteration's saved targets with other seeds, over the original iterations' mean returns (blue
// line), with the picked iteration as a red line, and every retrained policy as a point.
//
// Live retraining: "Retrain i+1" refits the picked iteration's successor on its saved targets
// with N seeds in the background (ExplorerSession::StartRetrain: the same records as `qscope
// retrain`, written into the run directory); the boxes fill in as fits finish, with a progress
// bar and Cancel. A click on a point shows that retrained net as the fitted curve Q_{i+1} of
// the Q-slice (and picks its iteration i), so a good and a bad retrain of the same targets can
// be compared on one slice.
#include <imgui.h>

#include <algorithm>
#include <string>

#include "explorer/panels/explorer_panel.h"
#include "figures/paper_figures.h"
#include "plot/plot_widget.h"

namespace qscope::explorer {
namespace {

class RetrainPanel final : public ExplorerPanel {
 public:
  using ExplorerPanel::ExplorerPanel;

  std::vector<app::NamedPlot> Plots() const override {
    if (spec_.series.empty()) return {};
    return {{"retrain", &spec_, &session_.state().retrain_plot}};
  }

 protected:
  void DrawPanel(const ExplorerFrame& f) override {
    DrawControls(f);
    if (!f.run.has_retrain()) {
      ImGui::TextWrapped(
          "This run has no retrain data yet: retrain an iteration above, or make some with "
          "`qscope retrain --run DIR ...`.");
      return;
    }
    const int shown = f.session.shown_retrain_seed();
    if (!built_ || built_dir_ != f.run.dir || built_iteration_ != f.state.iteration ||
        built_version_ != f.session.retrain_version() || built_shown_ != shown)
      Build(f, shown);
    const plot::PlotResult r =
        plot::DrawPlot("retrain", spec_, &f.state.retrain_plot, ImGui::GetContentRegionAvail());
    f.session.plot_layouts["retrain"] = r.layout;
    if (PlotClicked(r.hovered) && r.hover_series == points_series_ &&
        r.hover_index < point_records_.size()) {
      const RetrainRecord& rec = point_records_[r.hover_index];
      try {
        f.session.ShowRetrainedNet(rec.iteration, rec.seed_index);
        message_.clear();
      } catch (const std::exception& e) {
        message_ = e.what();
      }
    }
  }

 private:
  // The retrain button (seeds), the running job's progress and Cancel, and which net the
  // Q-slice shows as Q_{i+1}.
  void DrawControls(const ExplorerFrame& f) {
    ExplorerSession& s = f.session;
    const RetrainStatus st = s.retrain_status();
    const int next = f.state.iteration + 1;
    if (st.busy) {
      const float share = st.todo > 0 ? static_cast<float>(st.done) / st.todo : 0.0f;
      const std::string label = "iteration " + std::to_string(st.iteration) + ": " +
                                std::to_string(st.done) + "/" + std::to_string(st.todo) + " fits";
      ImGui::ProgressBar(share, ImVec2(16 * f.font_size, 0), label.c_str());
      ImGui::SameLine();
      if (ImGui::Button("Cancel##retrain")) s.CancelRetrain();
      RecordItem(s, "retrain_cancel");
    } else {
      const bool possible = next < f.run.num_iterations();
      if (!possible) ImGui::BeginDisabled();
      const std::string label = "Retrain " + std::to_string(next) + " on its targets##retrain";
      if (ImGui::Button(label.c_str())) {
        if (!s.StartRetrain(seeds_)) message_ = "a retraining job is still running";
      }
      RecordItem(s, "retrain_start");
      ImGui::SameLine();
      ImGui::SetNextItemWidth(5 * f.font_size);
      ImGui::InputInt("seeds##retrain", &seeds_, 1, 10);
      seeds_ = std::clamp(seeds_, 1, 1000);
      RecordItem(s, "retrain_seeds");
      if (!possible) ImGui::EndDisabled();
      if (st.cancelled) {
        ImGui::SameLine();
        ImGui::TextDisabled("cancelled after %d of %d fits", st.done, st.todo);
      }
      if (!st.error.empty()) ImGui::TextDisabled("retraining failed: %s", st.error.c_str());
    }
    const int shown = s.shown_retrain_seed();
    if (shown >= 0) {
      ImGui::TextDisabled("Q-slice: Q_%d retrained with seed %d", next, shown);
      ImGui::SameLine();
      if (ImGui::SmallButton("run's net##retrain")) s.ShowRunNet();
    } else if (f.run.has_retrain()) {
      ImGui::TextDisabled("click a point: its net becomes the Q-slice's Q_{i+1}");
    }
    if (!message_.empty()) ImGui::TextDisabled("%s", message_.c_str());
  }

  // Fig. 2 over every iteration of the run, the picked iteration, the retrained policies as
  // points (the shown one ringed).
  void Build(const ExplorerFrame& f, int shown) {
    const RunData& run = f.run;
    built_ = true;
    built_dir_ = run.dir;
    built_iteration_ = f.state.iteration;
    built_version_ = f.session.retrain_version();
    built_shown_ = shown;
    spec_ = figures::RetrainPlot(figures::IterationSeriesOf(run.algorithm, run.evals), run.retrains,
                                 0, run.num_iterations() - 1,
                                 "Retrained on the saved targets (boxes over seeds)",
                                 figures::Look::kScreen);
    spec_.legend_place = plot::LegendPlace::kBestOrOutside;  // the boxes stay visible
    spec_.series.push_back(PickedIterationLine(f.state.iteration));
    plot::Series points = plot::MakeSeries(plot::SeriesKind::kScatter, "retrained nets",
                                           plot::Color{0.35f, 0.35f, 0.35f, 0.8f});
    points.marker_size = 2.0f;
    plot::Series ring =
        plot::MakeSeries(plot::SeriesKind::kScatter, "", plot::Color{0.84f, 0.15f, 0.16f, 1});
    ring.marker = plot::Marker::kDiamond;
    ring.marker_size = 5.0f;
    point_records_.clear();
    for (const RetrainRecord& r : run.retrains) {
      points.x.push_back(r.iteration);
      points.y.push_back(r.eval.mean_return);
      point_records_.push_back(r);
      if (shown >= 0 && r.iteration == f.state.iteration + 1 && r.seed_index == shown) {
        ring.x.push_back(r.iteration);
        ring.y.push_back(r.eval.mean_return);
      }
    }
    points_series_ = static_cast<int>(spec_.series.size());
    spec_.series.push_back(std::move(points));
    if (!ring.x.empty()) spec_.series.push_back(std::move(ring));
  }

  plot::PlotSpec spec_;
  bool built_ = false;
  std::string built_dir_;
  int built_iteration_ = -1;
  uint64_t built_version_ = 0;
  int built_shown_ = -1;
  int points_series_ = -1;
  std::vector<RetrainRecord> point_records_;  // of the points series, in its order
  int seeds_ = 10;
  std::string message_;
};

}  // namespace

std::unique_ptr<ExplorerPanel> NewRetrainPanel(ExplorerSession* s) {
  return std::make_unique<RetrainPanel>(s);
}

}  // namespace qscope::explorer
