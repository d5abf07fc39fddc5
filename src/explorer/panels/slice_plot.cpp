#include "explorer/panels/slice_plot.h"

#include <cmath>

namespace qscope::explorer {
namespace {

using figures::Look;

figures::QSliceData SliceData(const ExplorerState& s, const SliceView& v, bool stochastic) {
  figures::QSliceData d;
  d.sweep = v.spec.sweep;
  d.x = v.curves.xs;
  d.truth.q_left = v.curves.q_left;
  d.truth.q_right = v.curves.q_right;
  d.truth.sem_left = v.curves.sem_left;
  d.truth.sem_right = v.curves.sem_right;
  d.error_band = stochastic;
  if (s.show_fitted && v.has_fitted) {
    d.fitted_name = "net Q_" + std::to_string(s.iteration + 1);
    d.fitted_x = v.net_x;
    d.fitted_left = v.fitted_left;
    d.fitted_right = v.fitted_right;
  }
  return d;
}

}  // namespace

figures::QSliceFigure BuildSlicePlot(const ExplorerState& s, const SliceView& v,
                                     const std::string& title, bool stochastic, double player_x) {
  figures::QSliceFigure p =
      figures::BuildQSlicePlot(SliceData(s, v, stochastic), title, Look::kScreen);
  // the dots are the point of the plot: a legend that would cover some goes outside
  p.spec.legend_place = plot::LegendPlace::kBestOrOutside;
  if (v.stale) {
    for (size_t k = 0; k < p.spec.series.size(); ++k) {
      if (p.series_action[k] >= 0 && !p.series_fitted[k]) p.spec.series[k].color.a = 0.35f;
    }
  }
  if (s.show_current_net && v.has_current) {
    for (int a = 0; a < 2; ++a) {
      plot::Series l = plot::MakeSeries(
          plot::SeriesKind::kLine,
          "net Q_" + std::to_string(s.iteration) + (a == 0 ? "(s, left)" : "(s, right)"),
          figures::ActionColor(a, true, Look::kScreen));
      l.line_width = 1.2f;
      l.dashed = true;
      l.color.a = 0.7f;
      l.x = v.net_x;
      l.y = a == 0 ? v.current_left : v.current_right;
      p.Add(std::move(l), a, true);
    }
  }
  if (std::isfinite(player_x)) {
    plot::Series m =
        plot::MakeSeries(plot::SeriesKind::kVLine, "", plot::Color{0.84f, 0.15f, 0.16f, 0.8f});
    m.value = player_x;
    m.dashed = true;
    p.Add(std::move(m), -1, false);
  }
  return p;
}

int SlicePointOf(const figures::QSliceFigure& p, const SliceView& v, int series, size_t index) {
  if (series < 0 || series >= static_cast<int>(p.series_action.size())) return -1;
  if (p.series_action[series] < 0) return -1;
  if (p.series_fitted[series]) return static_cast<int>(index);
  return index < v.curves.indices.size() ? v.curves.indices[index] : -1;
}

bool PlayHoveredPoint(const figures::QSliceFigure& p, const SliceView& v, const plot::PlotResult& r,
                      int level, ExplorerState* s) {
  if (r.hover_series < 0) return false;
  const int index = SlicePointOf(p, v, r.hover_series, r.hover_index);
  if (index < 0) return false;
  s->player_level = level;
  s->player_index = index;
  s->player_action = p.series_action[r.hover_series];
  s->player_step = 0;
  s->player_playing = true;
  return true;
}

}  // namespace qscope::explorer
