#include "plot/plot_layout.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>

namespace qscope::plot {

std::vector<Tick> AxisTicks(Range r, AxisScale scale, int max_ticks) {
  std::vector<Tick> out;
  if (scale == AxisScale::kLog) {
    const std::vector<double> decades = LogTicks(r, max_ticks);
    if (static_cast<int>(decades.size()) >= kMinTicks || !(r.lo > 0)) {
      for (double v : decades) out.push_back({v, FormatTick(v, v)});
      return out;
    }
    // less than a decade without 1-2-5 multiples inside: linear steps within the range
  }
  // a small axis (the magnifier's) still gets kMinTicks labels: finer steps until they fit
  for (int n = std::max(max_ticks, 2); n <= 4 * kMinTicks + max_ticks; ++n) {
    const std::vector<double> ticks = NiceTicks(r, n);
    if (static_cast<int>(ticks.size()) < kMinTicks && n < 4 * kMinTicks + max_ticks) continue;
    const double step = NiceStep(r.hi - r.lo, n);
    for (double v : ticks) out.push_back({v, FormatTick(v, step)});
    break;
  }
  return out;
}

namespace {

// An axis's own tick labels inside `r` when it has them (categories), else automatic ticks.
std::vector<Tick> SpecTicks(const AxisSpec& axis, Range r, int max_ticks) {
  if (axis.tick_labels.empty()) return AxisTicks(r, axis.scale, max_ticks);
  std::vector<Tick> out;
  for (const auto& [value, label] : axis.tick_labels)
    if (value >= std::min(r.lo, r.hi) && value <= std::max(r.lo, r.hi))
      out.push_back({value, label});
  return out;
}

// Does the segment a-b touch the rectangle? (Liang-Barsky clipping)
bool SegmentHitsRect(double ax, double ay, double bx, double by, float x0, float y0, float x1,
                     float y1) {
  double t0 = 0, t1 = 1;
  const double dx = bx - ax, dy = by - ay;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {ax - x0, x1 - ax, ay - y0, y1 - ay};
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0) {
      if (q[k] < 0) return false;
    } else {
      const double t = q[k] / p[k];
      if (p[k] < 0) {
        t0 = std::max(t0, t);
      } else {
        t1 = std::min(t1, t);
      }
      if (t0 > t1) return false;
    }
  }
  return true;
}

// The legend's size and rows, placed at (x0, y0).
LegendLayout LegendAt(const LegendLayout& shape, float x0, float y0) {
  LegendLayout l = shape;
  const float dx = x0 - shape.x0, dy = y0 - shape.y0;
  l.x0 += dx;
  l.x1 += dx;
  l.y0 += dy;
  l.y1 += dy;
  for (auto& r : l.rows) {
    r.x0 += dx;
    r.x1 += dx;
    r.y0 += dy;
    r.y1 += dy;
  }
  return l;
}

// The legend's box at the origin: one row per named series, widest name plus the swatch; or,
// with `line_width` > 0, the entries side by side in lines at most that wide.
LegendLayout LegendShape(const PlotSpec& spec, float font_px, const MeasureText& measure,
                         float line_width = 0) {
  LegendLayout l;
  const float fs = font_px;
  l.pad = std::round(0.4f * fs);
  l.row_h = std::round(1.3f * fs);
  l.swatch_w = std::round(1.6f * fs);
  float w = 0;
  float x = 0, y = l.pad;
  for (size_t i = 0; i < spec.series.size(); ++i) {
    if (spec.series[i].name.empty()) continue;
    const float text = measure(spec.series[i].name);
    if (line_width <= 0) {
      w = std::max(w, text);
      l.rows.push_back({static_cast<int>(i), 0, y, 0, y + l.row_h});
      y += l.row_h;
      continue;
    }
    const float entry = std::ceil(2 * l.pad + l.swatch_w + text);
    if (x > 0 && x + entry + l.pad > line_width) {  // the next line
      x = 0;
      y += l.row_h;
    }
    l.rows.push_back({static_cast<int>(i), x, y, x + entry, y + l.row_h});
    x += entry;
    w = std::max(w, x);
  }
  if (line_width <= 0) {
    l.x1 = std::ceil(3 * l.pad + l.swatch_w + w);
    for (auto& r : l.rows) r.x1 = l.x1;
    l.y1 = y + l.pad;
  } else {
    l.x1 = std::ceil(w + l.pad);
    l.y1 = l.rows.empty() ? 0 : l.rows.back().y1 + l.pad;
  }
  return l;
}

}  // namespace

namespace {

// The visible series in pixels, projected once, for counting what a legend would cover at each
// of the spots tried (the count as CountCovered defines it).
class CoverageCounter {
 public:
  CoverageCounter(const PlotSpec& spec, const std::set<std::string>& hidden, const PlotLayout& L) {
    for (const Series& s : spec.series) {
      if (!s.name.empty() && hidden.count(s.name)) continue;
      const AxisMap& ym = YMapOf(L, s);
      switch (s.kind) {
        case SeriesKind::kLine:
        case SeriesKind::kScatter:
        case SeriesKind::kBand: {
          Points p;
          p.line = s.kind == SeriesKind::kLine;
          const size_t m = std::min(s.x.size(), s.y.size());
          p.px.resize(m);
          p.py.resize(m);
          for (size_t i = 0; i < m; ++i) {
            p.px[i] = L.xm.ToPixel(s.x[i]);
            p.py[i] = ym.ToPixel(s.y[i]);
          }
          if (s.kind == SeriesKind::kBand) {
            for (size_t i = 0; i < std::min(m, s.y2.size()); ++i)
              p.band.push_back({p.px[i], ym.ToPixel(s.y2[i])});
          }
          // the box of each chunk's points (and of the point before it, which its first
          // segment starts from): a chunk whose box misses a rectangle adds nothing there
          for (size_t c0 = 0; c0 < m; c0 += kChunk) {
            std::array<double, 4> box = {INFINITY, INFINITY, -INFINITY, -INFINITY};
            for (size_t i = c0 > 0 ? c0 - 1 : 0; i < std::min(m, c0 + kChunk); ++i) {
              if (!std::isfinite(p.px[i]) || !std::isfinite(p.py[i])) continue;
              box = {std::min(box[0], p.px[i]), std::min(box[1], p.py[i]),
                     std::max(box[2], p.px[i]), std::max(box[3], p.py[i])};
            }
            p.chunks.push_back(box);
          }
          points_.push_back(std::move(p));
          break;
        }
        case SeriesKind::kBoxes:
          for (size_t g = 0; g < std::min(s.x.size(), s.groups.size()); ++g) {
            const BoxStats b = ComputeBoxStats(s.groups[g]);
            if (b.count == 0) continue;
            const double xa = L.xm.ToPixel(s.x[g] - s.box_width / 2),
                         xb = L.xm.ToPixel(s.x[g] + s.box_width / 2);
            boxes_.push_back({xa, ym.ToPixel(b.whisker_lo), xb, ym.ToPixel(b.whisker_hi)});
            for (double o : b.outliers) outliers_.push_back({L.xm.ToPixel(s.x[g]), ym.ToPixel(o)});
          }
          break;
        case SeriesKind::kHLine:
          hlines_.push_back(ym.ToPixel(s.value));
          break;
        case SeriesKind::kVLine:
          vlines_.push_back(L.xm.ToPixel(s.value));
          break;
        case SeriesKind::kHeatmap:
          break;  // fills the area: every place is as bad
      }
    }
  }

  int Count(float x0, float y0, float x1, float y1) const {
    int n = 0;
    auto inside = [&](double px, double py) {
      return px >= x0 && px <= x1 && py >= y0 && py <= y1;
    };
    // a segment whose box misses the rectangle cannot touch it (the clipping test would say so)
    auto hits = [&](double ax, double ay, double bx, double by) {
      if (std::max(ax, bx) < x0 || std::min(ax, bx) > x1 || std::max(ay, by) < y0 ||
          std::min(ay, by) > y1)
        return false;
      return SegmentHitsRect(ax, ay, bx, by, x0, y0, x1, y1);
    };
    for (const Points& p : points_) {
      for (size_t c = 0; c < p.chunks.size(); ++c) {
        const std::array<double, 4>& b = p.chunks[c];
        if (b[2] < x0 || b[0] > x1 || b[3] < y0 || b[1] > y1) continue;  // NaN-free box misses
        for (size_t i = c * kChunk; i < std::min(p.px.size(), (c + 1) * kChunk); ++i) {
          if (inside(p.px[i], p.py[i])) ++n;
          if (p.line && i > 0 && std::isfinite(p.px[i - 1]) && std::isfinite(p.px[i]) &&
              std::isfinite(p.py[i - 1]) && std::isfinite(p.py[i]) &&
              hits(p.px[i - 1], p.py[i - 1], p.px[i], p.py[i]))
            ++n;
        }
      }
      for (const auto& [bx, by] : p.band)
        if (inside(bx, by)) ++n;
    }
    for (const auto& b : boxes_) {
      // the box and whiskers count as several points each
      if (SegmentHitsRect(b[0], b[1], b[2], b[3], x0, y0, x1, y1) ||
          SegmentHitsRect(b[0], b[3], b[2], b[1], x0, y0, x1, y1))
        n += 5;
    }
    for (const auto& [ox, oy] : outliers_)
      if (inside(ox, oy)) ++n;
    for (double py : hlines_)
      if (py >= y0 && py <= y1) n += 3;
    for (double px : vlines_)
      if (px >= x0 && px <= x1) n += 3;
    return n;
  }

 private:
  static constexpr size_t kChunk = 64;  // points per chunk box
  struct Points {
    bool line = false;
    std::vector<double> px, py;
    std::vector<std::array<double, 4>> chunks;    // per kChunk points: x0, y0, x1, y1
    std::vector<std::pair<double, double>> band;  // the band's second edge
  };
  std::vector<Points> points_;
  std::vector<std::array<double, 4>> boxes_;  // whisker low corner, whisker high corner
  std::vector<std::pair<double, double>> outliers_;
  std::vector<double> hlines_, vlines_;
};

}  // namespace

std::string EllipsizeText(const std::string& text, float max_width, const MeasureText& measure) {
  if (measure(text) <= max_width) return text;
  const std::string dots = "...";
  if (measure(dots) > max_width) return "";
  // the longest prefix that ends before a space and fits with the dots (widths grow with the
  // prefix): never a cut inside a word
  size_t keep = 0;
  for (size_t i = text.find(' '); i != std::string::npos; i = text.find(' ', i + 1)) {
    if (measure(text.substr(0, i) + dots) > max_width) break;
    keep = i;
  }
  std::string prefix = text.substr(0, keep);
  while (!prefix.empty() && (prefix.back() == ' ' || prefix.back() == ',' || prefix.back() == ':' ||
                             prefix.back() == '(' || prefix.back() == '-'))
    prefix.pop_back();
  return prefix + dots;
}

int CountCovered(const PlotSpec& spec, const std::set<std::string>& hidden, const PlotLayout& L,
                 float x0, float y0, float x1, float y1) {
  return CoverageCounter(spec, hidden, L).Count(x0, y0, x1, y1);
}

HoverReadout ComputeHoverReadout(const PlotSpec& spec, const std::set<std::string>& hidden,
                                 const PlotLayout& L, double mouse_x, double mouse_y,
                                 double radius_px) {
  HoverReadout h;
  auto usable = [&](const Series& s) {
    return (s.name.empty() || !hidden.count(s.name)) &&
           (s.kind == SeriesKind::kLine || s.kind == SeriesKind::kScatter);
  };
  double best = radius_px;
  for (size_t si = 0; si < spec.series.size(); ++si) {
    const Series& s = spec.series[si];
    if (!usable(s)) continue;
    double dist = 0;
    const size_t i = NearestPoint(s.x.data(), s.y.data(), std::min(s.x.size(), s.y.size()), L.xm,
                                  YMapOf(L, s), mouse_x, mouse_y, &dist);
    if (i != SIZE_MAX && dist <= best) {
      best = dist;
      h.found = true;
      h.series = static_cast<int>(si);
      h.index = i;
    }
  }
  if (!h.found) return h;
  h.x = spec.series[h.series].x[h.index];
  h.x_name = QuantityName(spec.x, "x");
  const double px = L.xm.ToPixel(h.x);
  for (size_t si = 0; si < spec.series.size(); ++si) {
    const Series& s = spec.series[si];
    if (!usable(s)) continue;
    size_t pick = SIZE_MAX;
    double pick_d = 0.5;
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      const double d = std::fabs(L.xm.ToPixel(s.x[i]) - px);
      if (d <= pick_d && std::isfinite(s.y[i])) {
        pick_d = d;
        pick = i;
      }
    }
    if (static_cast<int>(si) == h.series) pick = h.index;
    if (pick == SIZE_MAX) continue;
    const AxisSpec& ya = s.right_axis ? spec.y2 : spec.y;
    h.entries.push_back(
        {static_cast<int>(si), pick, s.name.empty() ? QuantityName(ya, "y") : s.name, s.y[pick]});
  }
  return h;
}

PlotLayout ComputePlotLayout(const PlotSpec& spec, const PlotLimits& limits, float x0, float y0,
                             float x1, float y1, float font_px, const MeasureText& measure) {
  PlotState state;
  state.limits = limits;
  return ComputePlotLayout(spec, state, x0, y0, x1, y1, font_px, measure);
}

namespace {

// Where LayoutWithLegend puts the legend: inside (kBest and the corners), to the right of the
// data area, or in lines above it.
enum class LegendSpot { kInside, kRight, kAbove };

PlotLayout LayoutWithLegend(const PlotSpec& spec, const PlotState& state, float x0, float y0,
                            float x1, float y1, float font_px, const MeasureText& measure,
                            LegendSpot spot, bool* legend_fits) {
  const PlotLimits& limits = state.limits;
  PlotLayout L;
  L.x0 = x0;
  L.y0 = y0;
  L.x1 = x1;
  L.y1 = y1;
  L.font_px = font_px;
  const float pad = std::round(0.5f * font_px);
  L.tick_len = std::round(0.35f * font_px);
  L.label_gap = std::max(1.0f, std::round(0.2f * font_px));

  for (size_t i = 0; i < spec.series.size(); ++i) {
    if (spec.series[i].kind == SeriesKind::kHeatmap) {
      L.has_colorbar = true;
      L.colorbar_series = static_cast<int>(i);
      break;
    }
  }
  L.has_y2 = HasRightAxis(spec);
  const bool want_legend = spec.legend && state.legend;
  const bool above = spot == LegendSpot::kAbove;
  const LegendLayout legend_shape =
      LegendShape(spec, font_px, measure, above ? std::max(1.0f, x1 - x0 - 2 * pad) : 0);
  const bool has_entries = want_legend && !legend_shape.rows.empty();
  const bool legend_outside =
      has_entries && !above &&
      (spot == LegendSpot::kRight || spec.legend_place == LegendPlace::kOutsideRight);
  const bool legend_above = has_entries && above;

  const float title_bottom = y0 + pad + (spec.title.empty() ? 0 : std::round(1.3f * font_px) + pad);
  const float top = title_bottom + (legend_above ? legend_shape.y1 + pad : 0);
  const float bottom =
      y1 - pad - (spec.x.label.empty() ? 0 : font_px + pad) - font_px - L.tick_len - L.label_gap;
  const int max_y = std::max(2, static_cast<int>((bottom - top) / (2.2f * font_px)));
  L.yticks = SpecTicks(spec.y, limits.y, max_y);
  float ylabel_w = 0;
  for (const Tick& t : L.yticks) ylabel_w = std::max(ylabel_w, measure(t.label));
  const float left =
      x0 + pad + (spec.y.label.empty() ? 0 : font_px + pad) + ylabel_w + L.tick_len + L.label_gap;

  // from the right edge inwards: the outside legend, the colour bar, the right axis
  float right = x1 - pad;
  if (legend_outside) right -= legend_shape.x1 + pad;
  float edge = right;  // the outer edge of what comes next
  if (L.has_colorbar) {
    const Series& h = spec.series[L.colorbar_series];
    const Range cr = HeatmapColorRange(h);
    L.colorbar_ticks = AxisTicks(cr, h.color_log ? AxisScale::kLog : AxisScale::kLinear, max_y);
    float w = 0;
    for (const Tick& t : L.colorbar_ticks) w = std::max(w, measure(t.label));
    right -= (spec.colorbar_label.empty() ? 0 : font_px + pad) + w + L.tick_len + L.label_gap;
    L.colorbar_x1 = right;
    L.colorbar_x0 = right - std::round(1.1f * font_px);
    right = L.colorbar_x0 - font_px;
    edge = right;
  }
  if (L.has_y2) {
    L.y2ticks = AxisTicks(state.y2_limits, spec.y2.scale, max_y);
    float w = 0;
    for (const Tick& t : L.y2ticks) w = std::max(w, measure(t.label));
    if (!spec.y2.label.empty()) L.y2label_x = std::round(edge - font_px / 2);
    right = edge - (spec.y2.label.empty() ? 0 : font_px + pad) - w - L.tick_len - L.label_gap - 1;
  } else if (!L.has_colorbar) {
    // room for half of the last x tick label, which is centred on the right edge
    right = std::min(right, edge - std::max(0.0f, 1.6f * font_px - pad));
  }
  L.plot_x0 = std::round(left);
  L.plot_x1 = std::round(std::max(right, left + 10));
  L.plot_y0 = std::round(top);
  L.plot_y1 = std::round(std::max(bottom, top + 10));

  if (!spec.y.label.empty()) {
    const float data_h = L.plot_y1 - L.plot_y0, below = y1 - pad - L.plot_y0;
    L.y_label = spec.y.label;
    L.y_label_cy = (L.plot_y0 + L.plot_y1) / 2;
    if (measure(L.y_label) > data_h) {
      L.y_label = EllipsizeText(spec.y.label, below, measure);
      L.y_label_cy = std::round(L.plot_y0 + std::max(data_h, measure(L.y_label)) / 2);
    }
  }
  L.xm = AxisMap{limits.x, spec.x.scale, L.plot_x0, L.plot_x1};
  L.ym = AxisMap{limits.y, spec.y.scale, L.plot_y1, L.plot_y0};
  if (L.has_y2) L.ym2 = AxisMap{state.y2_limits, spec.y2.scale, L.plot_y1, L.plot_y0};
  // x ticks: as many as fit with a label-and-a-half of space each
  int max_x = std::max(2, static_cast<int>((L.plot_x1 - L.plot_x0) / (6.0f * font_px)));
  for (int attempt = 0; attempt < 4; ++attempt) {
    L.xticks = SpecTicks(spec.x, limits.x, max_x);
    float widest = 0;
    for (const Tick& t : L.xticks) widest = std::max(widest, measure(t.label));
    const int fit =
        std::max(2, static_cast<int>((L.plot_x1 - L.plot_x0) / (widest + 1.5f * font_px)));
    if (fit >= static_cast<int>(L.xticks.size()) || max_x <= 2) break;
    max_x = std::max(2, fit);
  }
  if (L.has_colorbar) {
    const Series& h = spec.series[L.colorbar_series];
    L.colorbar_map =
        AxisMap{HeatmapColorRange(h), h.color_log ? AxisScale::kLog : AxisScale::kLinear, L.plot_y1,
                L.plot_y0};
  }

  // the legend: outside on the right, at a named corner, or where it covers the least data
  if (want_legend && !legend_shape.rows.empty()) {
    const float w = legend_shape.x1, h = legend_shape.y1, m = std::round(0.4f * font_px);
    *legend_fits = w + 2 * m <= L.plot_x1 - L.plot_x0 && h + 2 * m <= L.plot_y1 - L.plot_y0;
    const float lx = L.plot_x0 + m, rx = L.plot_x1 - m - w,
                cx = std::round((L.plot_x0 + L.plot_x1 - w) / 2);
    const float ty = L.plot_y0 + m, by = L.plot_y1 - m - h,
                cy = std::round((L.plot_y0 + L.plot_y1 - h) / 2);
    if (legend_outside) {
      L.legend = LegendAt(legend_shape, x1 - pad - w, L.plot_y0);
    } else if (legend_above) {
      L.legend = LegendAt(legend_shape, std::round((x0 + x1 - w) / 2), title_bottom);
    } else {
      // matplotlib's order of preference: upper right, upper left, lower left, lower right,
      // right, centre left, centre right, lower centre, upper centre, centre
      std::vector<std::pair<float, float>> spots;
      switch (spec.legend_place) {
        case LegendPlace::kUpperLeft:
          spots = {{lx, ty}};
          break;
        case LegendPlace::kLowerLeft:
          spots = {{lx, by}};
          break;
        case LegendPlace::kLowerRight:
          spots = {{rx, by}};
          break;
        case LegendPlace::kUpperRight:
          spots = {{rx, ty}};
          break;
        default:
          spots = {{rx, ty}, {lx, ty}, {lx, by}, {rx, by}, {rx, cy},
                   {lx, cy}, {rx, cy}, {cx, by}, {cx, ty}, {cx, cy}};
          break;
      }
      int best = -1;
      const CoverageCounter counter(spec, state.hidden, L);
      for (const auto& [sx, sy] : spots) {
        const int covered = counter.Count(sx, sy, sx + w, sy + h);
        if (best < 0 || covered < best) {
          best = covered;
          L.legend = LegendAt(legend_shape, sx, sy);
          L.legend.covered_points = covered;
        }
      }
    }
    L.legend.shown = true;
  }
  return L;
}

}  // namespace

PlotLayout ComputePlotLayout(const PlotSpec& spec, const PlotState& state, float x0, float y0,
                             float x1, float y1, float font_px, const MeasureText& measure) {
  bool fits = true;
  PlotLayout L =
      LayoutWithLegend(spec, state, x0, y0, x1, y1, font_px, measure, LegendSpot::kInside, &fits);
  // outside when it does not fit inside, or (kBestOrOutside) covers data wherever it goes: on
  // the right unless that leaves less than half the width, or else in lines above the data
  // area unless that leaves less than 40 % of the height
  const bool covers = spec.legend_place == LegendPlace::kBestOrOutside && L.legend.shown &&
                      L.legend.covered_points > 0;
  if (!fits || covers) {
    for (const LegendSpot spot : {LegendSpot::kRight, LegendSpot::kAbove}) {
      PlotLayout out = LayoutWithLegend(spec, state, x0, y0, x1, y1, font_px, measure, spot, &fits);
      const float keep_w = spot == LegendSpot::kRight ? 0.5f : 1.0f;
      const float keep_h = spot == LegendSpot::kAbove ? 0.4f : 1.0f;
      if (out.plot_x1 - out.plot_x0 >= keep_w * (L.plot_x1 - L.plot_x0) &&
          out.plot_y1 - out.plot_y0 >= keep_h * (L.plot_y1 - L.plot_y0)) {
        L = std::move(out);
        break;
      }
    }
  }
  return L;
}

}  // namespace qscope::plot
