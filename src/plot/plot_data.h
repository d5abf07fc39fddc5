// A figure as data (house rule 1): series, axes and title. The same PlotSpec feeds the live
// widget (plot_widget.h), the SVG and CSV exports (plot_export.h) and the screenshots.
// The view (limits, hidden items, magnifier) is separate: PlotState, saved in scenes.
// GL-free.
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "plot/colormap.h"
#include "plot/plot_geometry.h"

namespace qscope::plot {

// Straight (non-premultiplied) RGBA, 0..1.
struct Color {
  float r = 0, g = 0, b = 0, a = 1;
  uint32_t ToImU32() const;   // ImGui's IM_COL32 packing (R in the low byte)
  std::string ToHex() const;  // "#rrggbb" for SVG
};

// The default colour cycle (matplotlib's tab10).
Color CycleColor(int index);

enum class SeriesKind {
  kLine,     // x, y: polyline; NaN in x or y breaks it
  kScatter,  // x, y: markers
  kBand,     // x, y (lower), y2 (upper): shaded area between two curves; NaN breaks it
  kBoxes,    // x: box positions, groups: one data vector per position
  kHLine,    // value: horizontal reference line at y = value
  kVLine,    // value: vertical reference line at x = value
  kHeatmap,  // grid (ny rows of nx, row 0 at grid_y.lo) over grid_x x grid_y, through colormap
};

enum class Marker { kNone, kCircle, kSquare, kDiamond, kTriangle, kCross, kPlus };

struct Series {
  SeriesKind kind = SeriesKind::kLine;
  std::string name;  // legend entry (and CSV column); empty: not in the legend
  Color color;
  float line_width = 1.5f;  // pixels at UI scale 1
  Marker marker =
      Marker::kNone;         // on kLine: drawn at every (decimated) point; kScatter: default circle
  float marker_size = 2.5f;  // radius in pixels at UI scale 1
  bool dashed = false;       // reference lines
  bool right_axis = false;   // plotted against the right-hand y axis (PlotSpec::y2)

  std::vector<double> x, y, y2;
  std::vector<std::vector<double>> groups;  // kBoxes
  double box_width = 0.6;                   // kBoxes, in x data units
  double value = 0;                         // kHLine / kVLine

  std::vector<float> grid;  // kHeatmap
  int nx = 0, ny = 0;
  Range grid_x, grid_y;
  Colormap colormap = Colormap::kViridis;
  Range color_range{0, 0};  // invalid (lo >= hi): the finite min/max of grid
  bool color_log = false;
};

// A series of `kind` with a legend name and colour, everything else default.
Series MakeSeries(SeriesKind kind, std::string name, Color color);

struct AxisSpec {
  std::string label;
  AxisScale scale = AxisScale::kLinear;
  std::string quantity;  // short name in the hover readout ("theta"); empty: the label
  Range fixed{0, 0};     // valid: fitting shows exactly this range (a share: [0, 1])
  // fixed ticks with their own text (categories: "10 / 200"); empty: automatic ticks
  std::vector<std::pair<double, std::string>> tick_labels;
};

// Where the legend goes: kBest covers the fewest data points inside the axes (matplotlib's
// loc="best"); kOutsideRight sits right of the axes and covers nothing; kBestOrOutside is kBest
// where some spot inside covers nothing, else outside on the right when that leaves the data
// area at least half its width (the screen's plots, whose data must stay visible).
enum class LegendPlace {
  kBest,
  kOutsideRight,
  kUpperRight,
  kUpperLeft,
  kLowerLeft,
  kLowerRight,
  kBestOrOutside
};

struct PlotSpec {
  std::string title;
  AxisSpec x, y;
  AxisSpec y2;  // the right-hand y axis, shown when a series has right_axis
  std::vector<Series> series;
  bool legend = true;
  LegendPlace legend_place = LegendPlace::kBest;
  std::string colorbar_label;  // shown beside the colour bar of the first heat map
};

// The data limits of all visible series (for fit), per axis; an axis with a valid `fixed` range
// gets it. `y2` (may be null) receives the right axis's (series with right_axis).
void DataRanges(const PlotSpec& spec, const std::set<std::string>& hidden, Range* x, Range* y,
                Range* y2 = nullptr);
// True when some series is plotted against the right-hand y axis.
bool HasRightAxis(const PlotSpec& spec);
// The name of an axis's quantity in readouts: its quantity, else its label, else `fallback`.
std::string QuantityName(const AxisSpec& axis, const char* fallback);
// The colour range of a heat map: its color_range if valid, else the finite min/max.
Range HeatmapColorRange(const Series& s);

}  // namespace qscope::plot
