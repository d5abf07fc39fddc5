// Where the parts of a plot go (title, axes, ticks, labels, colour bar, legend) for a given
// rectangle and font size. GL-free: the ImGui widget and the SVG export share it, so both
// show the same ticks and proportions.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "plot/plot_data.h"
#include "plot/plot_state.h"

namespace qscope::plot {

// Width in pixels of a text at the layout's font size.
using MeasureText = std::function<float(const std::string&)>;

struct Tick {
  double value;
  std::string label;
};

// The legend's box and rows (pixels), shared by the widget and the exports.
struct LegendLayout {
  bool shown = false;
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // the box
  float row_h = 0;                       // rows start at y0 + pad
  float pad = 0;
  float swatch_w = 0;  // the line/marker sample left of each name
  // One entry: a row of its own (a column of entries), or a place in a line of several (the
  // legend above the data area).
  struct Row {
    int series;  // index into PlotSpec::series
    float x0, y0, x1, y1;
  };
  std::vector<Row> rows;
  int covered_points = 0;  // data points and segments under the box (kBest minimises it)
};

struct PlotLayout {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;                      // the whole plot (pixels)
  float plot_x0 = 0, plot_y0 = 0, plot_x1 = 0, plot_y1 = 0;  // the data area
  float font_px = 16;
  float tick_len = 0;
  float label_gap = 0;  // between a tick and its label
  AxisMap xm, ym;       // data -> pixels for the current limits
  std::vector<Tick> xticks, yticks;
  bool has_y2 = false;  // the right-hand y axis (series with right_axis)
  AxisMap ym2;
  std::vector<Tick> y2ticks;
  float y2label_x = 0;  // centre of the right axis's (rotated) label
  // spec.y.label as drawn (rotated, left of the ticks): centred on the data area, or when
  // longer, on the data area and the x axis below it, shortened when longer still
  std::string y_label;
  float y_label_cy = 0;
  LegendLayout legend;
  bool has_colorbar = false;
  int colorbar_series = -1;  // index of the heat map the colour bar shows
  float colorbar_x0 = 0, colorbar_x1 = 0;
  AxisMap colorbar_map;  // colour value -> pixel (vertical)
  std::vector<Tick> colorbar_ticks;
  // the title as the widget drew it (its box; shortened with "..." to fit): set by DrawPlot
  float title_x0 = 0, title_y0 = 0, title_x1 = 0, title_y1 = 0;
  bool title_shortened = false;
};

// The layout of `spec` shown with `state` (its limits, hidden series and legend toggle) in the
// rectangle (x0, y0)-(x1, y1) at `font_px`. A legend that does not fit inside the data area is
// placed outside, on the right, when that leaves at least half of the data area's width.
PlotLayout ComputePlotLayout(const PlotSpec& spec, const PlotState& state, float x0, float y0,
                             float x1, float y1, float font_px, const MeasureText& measure);
// The same with only limits given (nothing hidden, legend on).
PlotLayout ComputePlotLayout(const PlotSpec& spec, const PlotLimits& limits, float x0, float y0,
                             float x1, float y1, float font_px, const MeasureText& measure);

// The y map a series is drawn with (the right axis's for right_axis series).
inline const AxisMap& YMapOf(const PlotLayout& L, const Series& s) {
  return s.right_axis && L.has_y2 ? L.ym2 : L.ym;
}

// What the hover tooltip shows: the point of a visible line or scatter nearest to the mouse
// (within `radius_px`), and every visible line/scatter with a point at the same x (within half
// a pixel), in series order: theta and Q left/right true and fitted; iteration and return.
struct HoverReadout {
  bool found = false;
  int series = -1;  // the nearest point's series and index
  size_t index = 0;
  std::string x_name;  // the x quantity (AxisSpec::quantity, else its label, else "x")
  double x = 0;
  struct Entry {
    int series;
    size_t index;
    std::string name;  // the series name, else the y quantity
    double y;
  };
  std::vector<Entry> entries;
};
HoverReadout ComputeHoverReadout(const PlotSpec& spec, const std::set<std::string>& hidden,
                                 const PlotLayout& L, double mouse_x, double mouse_y,
                                 double radius_px);

// How many data points and segments of the visible series fall inside the pixel rectangle
// (the "badness" of a legend position, as matplotlib's loc="best").
int CountCovered(const PlotSpec& spec, const std::set<std::string>& hidden, const PlotLayout& L,
                 float x0, float y0, float x1, float y1);

// `text` shortened to fit `max_width` (as `measure` measures it) with "..." at the end, cut
// after a whole word, never inside one ("..." alone when not even the first word fits); `text`
// itself when it fits, "" when not even "..." fits. The explorer's panel text and the plots'
// titles and axis labels all use this rule.
std::string EllipsizeText(const std::string& text, float max_width, const MeasureText& measure);

// Every axis shows at least this many labelled ticks (a valid, finite range).
constexpr int kMinTicks = 3;

// Ticks with labels for an axis (linear: nice numbers, log: decades, or linear steps when
// fewer than kMinTicks decades or 1-2-5 multiples fall inside). At least kMinTicks ticks, even
// when `max_ticks` is smaller (a tiny axis gets finer steps).
std::vector<Tick> AxisTicks(Range r, AxisScale scale, int max_ticks);

}  // namespace qscope::plot
