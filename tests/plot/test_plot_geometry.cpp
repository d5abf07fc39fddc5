// Plot geometry without GL: ticks, axis maps, decimation, box statistics, zoom/pan/fit.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "plot/plot_geometry.h"
#include "plot/plot_layout.h"

using namespace qscope::plot;

TEST_CASE("nice ticks are 1-2-5 multiples inside the range", "[plot]") {
  CHECK(NiceStep(1.0, 6) == Approx(0.2));
  CHECK(NiceStep(10.0, 11) == Approx(1.0));
  CHECK(NiceStep(0.037, 5) == Approx(0.01));
  const auto t = NiceTicks({-0.2094, 0.2094}, 6);
  REQUIRE(t.size() == 5);
  CHECK(t[0] == Approx(-0.2));
  CHECK(t[2] == 0.0);  // exactly zero, not 1e-17
  CHECK(t[4] == Approx(0.2));
  const auto u = NiceTicks({3, 17}, 8);
  CHECK(u.front() == Approx(4));
  CHECK(u.back() == Approx(16));
  for (size_t i = 1; i < u.size(); ++i) CHECK(u[i] - u[i - 1] == Approx(2));
  CHECK(NiceTicks({0, 1}, 11).size() == 11);
  CHECK(NiceTicks({1, 0}, 5).empty());  // invalid range
}

TEST_CASE("tick labels use the decimals the step needs", "[plot]") {
  CHECK(FormatTick(0.25, 0.25) == "0.25");
  CHECK(FormatTick(0.5, 0.25) == "0.50");
  CHECK(FormatTick(-3, 1) == "-3");
  CHECK(FormatTick(0.1, 0.1) == "0.1");
  CHECK(FormatTick(0, 0.1) == "0");
  CHECK(FormatTick(1e-5, 1e-5) == "1e-05");
  CHECK(FormatTick(2000, 500) == "2000");
}

TEST_CASE("log ticks are decades, or 1-2-5 within two decades", "[plot]") {
  const auto t = LogTicks({1e-3, 1e3}, 10);
  REQUIRE(t.size() == 7);
  CHECK(t[0] == Approx(1e-3));
  CHECK(t[6] == Approx(1e3));
  const auto u = LogTicks({1, 50}, 10);
  CHECK(u == std::vector<double>{1, 2, 5, 10, 20, 50});
  CHECK(LogTicks({1e-10, 1e10}, 5).size() <= 6);
  CHECK(LogTicks({-1, 10}, 5).empty());
}

TEST_CASE("axis maps are exact at the ends and invert", "[plot]") {
  AxisMap x{{0, 1}, AxisScale::kLinear, 100, 500};
  CHECK(x.ToPixel(0) == 100);
  CHECK(x.ToPixel(1) == 500);
  CHECK(x.ToPixel(0.25) == 200);
  CHECK(x.FromPixel(300) == Approx(0.5));
  AxisMap y{{0, 1}, AxisScale::kLinear, 400, 0};  // y grows downwards
  CHECK(y.ToPixel(1) == 0);
  CHECK(y.ToPixel(0.75) == 100);
  AxisMap l{{1, 1000}, AxisScale::kLog, 0, 300};
  CHECK(l.ToPixel(10) == Approx(100));
  CHECK(l.FromPixel(200) == Approx(100));
  CHECK(std::isnan(l.ToPixel(-1)));
}

TEST_CASE("line decimation keeps first, min, max, last per pixel column", "[plot]") {
  // 1000 points over 10 pixels: a sawtooth with extremes at known places
  std::vector<double> xs, ys;
  for (int i = 0; i < 1000; ++i) {
    xs.push_back(i / 1000.0);
    ys.push_back(i == 537 ? 5.0 : (i == 538 ? -5.0 : std::sin(i * 0.1)));
  }
  AxisMap xm{{0, 1}, AxisScale::kLinear, 0, 10};
  AxisMap ym{{-5, 5}, AxisScale::kLinear, 100, 0};
  const auto pieces = DecimateLine(xs.data(), ys.data(), xs.size(), xm, ym);
  REQUIRE(pieces.size() == 1);
  CHECK(pieces[0].size() <= 40);
  // the spike at 537/538 (column 5) survives decimation
  float top = 1e9f, bottom = -1e9f;
  for (const Vec2f& p : pieces[0]) {
    top = std::min(top, p.y);
    bottom = std::max(bottom, p.y);
  }
  CHECK(top == Approx(0));
  CHECK(bottom == Approx(100));
  // every column's min and max equal the brute-force min and max
  for (int c = 0; c < 10; ++c) {
    double lo = 1e9, hi = -1e9;
    for (size_t i = 0; i < xs.size(); ++i) {
      if (std::floor(xm.ToPixel(xs[i])) == c) {
        lo = std::min(lo, ym.ToPixel(ys[i]));
        hi = std::max(hi, ym.ToPixel(ys[i]));
      }
    }
    double dlo = 1e9, dhi = -1e9;
    for (const Vec2f& p : pieces[0]) {
      if (std::floor(p.x) == c) {
        dlo = std::min(dlo, static_cast<double>(p.y));
        dhi = std::max(dhi, static_cast<double>(p.y));
      }
    }
    CHECK(dlo == Approx(lo).margin(1e-3));
    CHECK(dhi == Approx(hi).margin(1e-3));
  }
  // the first and last points are kept in order
  CHECK(pieces[0].front().x == Approx(0));
  CHECK(pieces[0].back().x == Approx(xm.ToPixel(xs.back())));
}

TEST_CASE("NaN breaks a line into pieces", "[plot]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> xs = {0, 1, 2, 3, 4, 5, 6};
  std::vector<double> ys = {0, 1, nan, 3, 4, nan, nan};
  AxisMap xm{{0, 6}, AxisScale::kLinear, 0, 600};
  AxisMap ym{{0, 6}, AxisScale::kLinear, 600, 0};
  const auto pieces = DecimateLine(xs.data(), ys.data(), xs.size(), xm, ym);
  REQUIRE(pieces.size() == 2);
  CHECK(pieces[0].size() == 2);
  CHECK(pieces[1].size() == 2);
  CHECK(pieces[1][0].x == Approx(300));
}

TEST_CASE("scatter decimation keeps one point per occupied pixel", "[plot]") {
  std::vector<double> xs, ys;
  for (int i = 0; i < 10000; ++i) {
    xs.push_back((i % 100) / 100.0);
    ys.push_back((i / 100) / 100.0);
  }
  xs.push_back(0.5);
  ys.push_back(0.5);                              // a duplicate pixel
  AxisMap xm{{0, 1}, AxisScale::kLinear, 0, 50};  // 2 points per pixel in each direction
  AxisMap ym{{0, 1}, AxisScale::kLinear, 50, 0};
  const auto keep = DecimateScatter(xs.data(), ys.data(), xs.size(), xm, ym, 0, 0, 50, 50);
  // 100 x-values over pixels 0..49.5 round to 51 distinct columns (0..50), same for rows
  CHECK(keep.size() <= 51 * 51);
  CHECK(keep.size() >= 50 * 50);
  CHECK(keep.front() == 0);
  std::set<std::pair<long, long>> seen;
  for (size_t i : keep)
    CHECK(seen.insert({std::lround(xm.ToPixel(xs[i])), std::lround(ym.ToPixel(ys[i]))}).second);
}

TEST_CASE("box statistics match numpy percentiles and 1.5 IQR whiskers", "[plot]") {
  // numpy.percentile([1..9, 100], [25, 50, 75]) = [3.25, 5.5, 7.75]
  std::vector<double> v = {5, 3, 9, 1, 7, 100, 2, 8, 4, 6, std::nan("")};
  const BoxStats b = ComputeBoxStats(v);
  CHECK(b.count == 10);
  CHECK(b.q1 == Approx(3.25));
  CHECK(b.median == Approx(5.5));
  CHECK(b.q3 == Approx(7.75));
  CHECK(b.whisker_lo == 1);
  CHECK(b.whisker_hi == 9);  // 100 is beyond q3 + 1.5 IQR = 14.5
  REQUIRE(b.outliers.size() == 1);
  CHECK(b.outliers[0] == 100);
  CHECK(ComputeBoxStats({}).count == 0);
  CHECK(ComputeBoxStats({2}).median == 2);
}

TEST_CASE("zoom keeps the anchor, pan moves by pixels, fit pads", "[plot]") {
  const Range r{0, 10};
  const Range z = ZoomRange(r, 2, 0.5, AxisScale::kLinear);
  CHECK(z.lo == Approx(1));
  CHECK(z.hi == Approx(6));
  // the anchor's relative position is unchanged
  CHECK((2 - z.lo) / (z.hi - z.lo) == Approx((2 - r.lo) / (r.hi - r.lo)));
  const Range lz = ZoomRange({1, 1e4}, 10, 0.5, AxisScale::kLog);
  CHECK(lz.lo == Approx(std::pow(10, 0.5)));
  CHECK(lz.hi == Approx(std::pow(10, 2.5)));                 // log10: 1 + (4 - 1) / 2
  const Range p = PanRange(r, 50, 500, AxisScale::kLinear);  // drag right by 10 % of the width
  CHECK(p.lo == Approx(-1));
  CHECK(p.hi == Approx(9));
  const Range py =
      PanRange(r, 50, -500, AxisScale::kLinear);  // y axis: dragging down shows higher values
  CHECK(py.lo == Approx(1));
  const Range f = FitRange({1, 2, 3, std::nan(""), 5}, AxisScale::kLinear, 0.05);
  CHECK(f.lo == Approx(0.8));
  CHECK(f.hi == Approx(5.2));
  CHECK(FitRange({}, AxisScale::kLinear).hi == 1);
  CHECK(FitRange({3}, AxisScale::kLinear).lo == 2.5);
  CHECK(FitRange({-1, 10, 1000}, AxisScale::kLog, 0).lo == Approx(10));
  AxisMap xm{{0, 10}, AxisScale::kLinear, 0, 100};
  const Range b = RangeFromPixels(xm, 70, 20);
  CHECK(b.lo == Approx(2));
  CHECK(b.hi == Approx(7));
  CHECK(WheelZoomFactor(1) == Approx(0.8));
  CHECK(WheelZoomFactor(-1) == Approx(1.25));
}

TEST_CASE("nearest point is found in pixel distance", "[plot]") {
  std::vector<double> xs = {0, 1, 2, std::nan("")}, ys = {0, 10, 0, 0};
  AxisMap xm{{0, 2}, AxisScale::kLinear, 0, 200};
  AxisMap ym{{0, 10}, AxisScale::kLinear, 100, 0};
  double d = 0;
  CHECK(NearestPoint(xs.data(), ys.data(), 4, xm, ym, 105, 5, &d) == 1);
  CHECK(d == Approx(std::hypot(5, 5)));
  CHECK(NearestPoint(xs.data(), ys.data(), 0, xm, ym, 0, 0, &d) == SIZE_MAX);
}

TEST_CASE("layout puts the plot area inside the rectangle with room for labels", "[plot]") {
  PlotSpec spec;
  spec.title = "t";
  spec.x.label = "x";
  spec.y.label = "y";
  const MeasureText measure = [](const std::string& s) { return 8.0f * s.size(); };
  const PlotLayout L = ComputePlotLayout(spec, {{0, 1}, {-100, 100}}, 0, 0, 800, 500, 16, measure);
  CHECK(L.plot_x0 > 40);
  CHECK(L.plot_x1 < 800);
  CHECK(L.plot_y0 > 20);
  CHECK(L.plot_y1 < 460);
  CHECK(L.xm.ToPixel(0) == L.plot_x0);
  CHECK(L.ym.ToPixel(100) == L.plot_y0);
  CHECK(L.xticks.size() >= 3);
  CHECK(L.yticks.front().label == "-100");
  CHECK_FALSE(L.has_colorbar);
}

TEST_CASE("polylines split at sharp turns into runs sharing their ends", "[plot]") {
  // straight, two 45 degree bends, then a reversal, then a right angle (90 > 60)
  const std::vector<Vec2f> pts{{0, 0}, {10, 0}, {20, 0}, {30, 10}, {30, 50}, {31, 0}, {41, 0}};
  const auto runs = SplitAtSharpTurns(pts, 60);
  REQUIRE(runs.size() == 3);
  CHECK(runs[0].size() == 5);  // 0..4: the 45 degree bends stay in the run
  CHECK(runs[1].size() == 2);  // 4 -> 5 after the reversal
  CHECK(runs[2].size() == 2);  // 5 -> 6 after the right angle
  CHECK(runs[1].front().y == runs[0].back().y);
  CHECK(runs[2].front().x == runs[1].back().x);
  // repeated points do not split or vanish
  const auto same = SplitAtSharpTurns({{0, 0}, {0, 0}, {5, 0}}, 60);
  REQUIRE(same.size() == 1);
  CHECK(same[0].size() == 3);
}

TEST_CASE("every axis gets at least three distinct tick labels, also tiny ones", "[plot]") {
  struct Case {
    Range r;
    AxisScale scale;
    int max_ticks;
  };
  for (const Case& c :
       {Case{{88.0011, 88.0019}, AxisScale::kLinear, 2},
        Case{{95.97, 96.02}, AxisScale::kLinear, 2}, Case{{0, 1}, AxisScale::kLinear, 2},
        Case{{-1e-9, 3e-9}, AxisScale::kLinear, 1}, Case{{1e5, 1e5 + 1}, AxisScale::kLinear, 3},
        Case{{2, 3}, AxisScale::kLog, 2}, Case{{1.1, 1.2}, AxisScale::kLog, 5},
        Case{{1, 1e6}, AxisScale::kLog, 8}}) {
    INFO("range " << c.r.lo << ".." << c.r.hi << " max " << c.max_ticks);
    const auto ticks = AxisTicks(c.r, c.scale, c.max_ticks);
    CHECK(ticks.size() >= 3);
    for (size_t i = 0; i < ticks.size(); ++i) {
      CHECK(ticks[i].value >= c.r.lo - 1e-12 * std::fabs(c.r.lo));
      CHECK(ticks[i].value <= c.r.hi + 1e-12 * std::fabs(c.r.hi));
      if (i > 0) CHECK(ticks[i].label != ticks[i - 1].label);
    }
  }
}

namespace {
float Measure8(const std::string& s) { return 8.0f * static_cast<float>(s.size()); }
}  // namespace

TEST_CASE("the legend goes where it covers the fewest data points, or outside", "[plot]") {
  PlotSpec spec;
  // a rising line: the upper right and lower left corners are on the data
  Series up = MakeSeries(SeriesKind::kLine, "rising", CycleColor(0));
  for (int i = 0; i <= 100; ++i) {
    up.x.push_back(i / 100.0);
    up.y.push_back(i / 100.0);
  }
  Series dots = MakeSeries(SeriesKind::kScatter, "dots", CycleColor(1));
  dots.x = {0.9, 0.95, 0.1};
  dots.y = {0.95, 0.9, 0.05};
  spec.series = {up, dots};
  PlotState st;
  st.limits = {{0, 1}, {0, 1}};
  const PlotLayout L = ComputePlotLayout(spec, st, 0, 0, 800, 500, 16, Measure8);
  REQUIRE(L.legend.shown);
  CHECK(L.legend.rows.size() == 2);
  CHECK(L.legend.covered_points == 0);
  CHECK(CountCovered(spec, st.hidden, L, L.legend.x0, L.legend.y0, L.legend.x1, L.legend.y1) == 0);
  // not on the diagonal: upper left or lower right
  const bool upper_left = L.legend.x0 < (L.plot_x0 + L.plot_x1) / 2 && L.legend.y0 < 100;
  const bool lower_right = L.legend.x0 > (L.plot_x0 + L.plot_x1) / 2 && L.legend.y1 > 400;
  CHECK((upper_left || lower_right));
  // the upper right would have covered points
  CHECK(CountCovered(spec, st.hidden, L, L.plot_x1 - (L.legend.x1 - L.legend.x0), L.plot_y0,
                     L.plot_x1, L.plot_y0 + (L.legend.y1 - L.legend.y0)) > 0);

  spec.legend_place = LegendPlace::kOutsideRight;
  const PlotLayout out = ComputePlotLayout(spec, st, 0, 0, 800, 500, 16, Measure8);
  REQUIRE(out.legend.shown);
  CHECK(out.legend.x0 > out.plot_x1);
  CHECK(out.legend.x1 <= 800);
  CHECK(out.plot_x1 < L.plot_x1);

  // kBestOrOutside: inside where a spot covers nothing (as kBest), outside when every spot
  // inside would cover data (a grid of dots over the whole area)
  spec.legend_place = LegendPlace::kBestOrOutside;
  const PlotLayout best_or_out = ComputePlotLayout(spec, st, 0, 0, 800, 500, 16, Measure8);
  CHECK(best_or_out.legend.x0 == L.legend.x0);
  CHECK(best_or_out.legend.y0 == L.legend.y0);
  PlotSpec crowded = spec;
  Series grid = MakeSeries(SeriesKind::kScatter, "grid", CycleColor(2));
  for (int i = 0; i <= 40; ++i) {
    for (int j = 0; j <= 40; ++j) {
      grid.x.push_back(i / 40.0);
      grid.y.push_back(j / 40.0);
    }
  }
  crowded.series.push_back(grid);
  crowded.legend_place = LegendPlace::kBest;
  const PlotLayout crowded_in = ComputePlotLayout(crowded, st, 0, 0, 800, 500, 16, Measure8);
  CHECK(crowded_in.legend.covered_points > 0);
  CHECK(crowded_in.legend.x1 <= crowded_in.plot_x1);
  crowded.legend_place = LegendPlace::kBestOrOutside;
  const PlotLayout crowded_out = ComputePlotLayout(crowded, st, 0, 0, 800, 500, 16, Measure8);
  CHECK(crowded_out.legend.x0 > crowded_out.plot_x1);
  CHECK(crowded_out.legend.covered_points == 0);

  // a legend taller than the data area goes outside too (room is left for the data)
  spec.legend_place = LegendPlace::kBest;
  spec.series[0].name = std::string(30, 'n');
  const PlotLayout wide = ComputePlotLayout(spec, st, 0, 0, 800, 100, 16, Measure8);
  REQUIRE(wide.legend.shown);
  CHECK(wide.legend.x0 >= wide.plot_x1);
  CHECK(wide.plot_x1 - wide.plot_x0 > 300);

  st.legend = false;  // the user's toggle
  CHECK_FALSE(ComputePlotLayout(spec, st, 0, 0, 800, 500, 16, Measure8).legend.shown);
}

TEST_CASE("a right-hand axis has its own range, ticks and room", "[plot]") {
  PlotSpec spec;
  spec.y2.label = "share";
  spec.y2.fixed = {0, 1};
  Series ret = MakeSeries(SeriesKind::kLine, "return", CycleColor(0));
  ret.x = {0, 1, 2};
  ret.y = {0, 2500, 5000};
  Series share = MakeSeries(SeriesKind::kScatter, "share", CycleColor(1));
  share.right_axis = true;
  share.x = {0, 1, 2};
  share.y = {0.1, 0.4, 0.9};
  spec.series = {ret, share};
  PlotState st;
  DataRanges(spec, st.hidden, &st.limits.x, &st.limits.y, &st.y2_limits);
  CHECK(st.y2_limits == Range{0, 1});
  CHECK(st.limits.y.hi > 5000);
  const PlotLayout L = ComputePlotLayout(spec, st, 0, 0, 800, 500, 16, Measure8);
  REQUIRE(L.has_y2);
  CHECK(L.y2ticks.size() >= 3);
  CHECK(L.y2ticks.front().value == 0);
  CHECK(L.y2ticks.back().value == 1);
  CHECK(L.ym2.ToPixel(1) == Approx(L.plot_y0));
  CHECK(L.ym2.ToPixel(0) == Approx(L.plot_y1));
  CHECK(&YMapOf(L, share) == &L.ym2);
  CHECK(&YMapOf(L, ret) == &L.ym);
  // the right axis's labels fit between the plot and the edge
  CHECK(L.plot_x1 + L.tick_len + 8 * 3 + 16 < 800);
  spec.series[1].right_axis = false;
  CHECK_FALSE(ComputePlotLayout(spec, st, 0, 0, 800, 500, 16, Measure8).has_y2);
}

TEST_CASE("the hover readout lists every series at the nearest point's x", "[plot]") {
  PlotSpec spec;
  spec.x.label = "pole angle theta (rad)";
  spec.x.quantity = "theta";
  spec.y.quantity = "Q";
  Series left = MakeSeries(SeriesKind::kLine, "Q left", CycleColor(0));
  Series right = MakeSeries(SeriesKind::kLine, "Q right", CycleColor(1));
  Series fitted = MakeSeries(SeriesKind::kLine, "", CycleColor(2));
  for (int i = 0; i <= 10; ++i) {
    left.x.push_back(i * 0.1);
    left.y.push_back(i);
    right.x.push_back(i * 0.1);
    right.y.push_back(10 - i);
    fitted.x.push_back(i * 0.1);
    fitted.y.push_back(5);
  }
  Series other = MakeSeries(SeriesKind::kScatter, "elsewhere", CycleColor(3));
  other.x = {0.55};
  other.y = {3};
  spec.series = {left, right, fitted, other};
  PlotState st;
  st.limits = {{0, 1}, {0, 10}};
  const PlotLayout L = ComputePlotLayout(spec, st, 0, 0, 800, 500, 16, Measure8);
  // near left's point 3 (x = 0.3, y = 3)
  const HoverReadout h =
      ComputeHoverReadout(spec, st.hidden, L, L.xm.ToPixel(0.3) + 2, L.ym.ToPixel(3) - 1, 32);
  REQUIRE(h.found);
  CHECK(h.series == 0);
  CHECK(h.index == 3);
  CHECK(h.x_name == "theta");
  CHECK(h.x == Approx(0.3));
  REQUIRE(h.entries.size() == 3);  // not "elsewhere" (another x)
  CHECK(h.entries[0].name == "Q left");
  CHECK(h.entries[0].y == 3);
  CHECK(h.entries[1].name == "Q right");
  CHECK(h.entries[1].y == 7);
  CHECK(h.entries[2].name == "Q");  // unnamed: the y quantity
  // hidden series are left out; far from every point nothing is found
  st.hidden.insert("Q right");
  CHECK(ComputeHoverReadout(spec, st.hidden, L, L.xm.ToPixel(0.3), L.ym.ToPixel(3), 32)
            .entries.size() == 2);
  CHECK_FALSE(
      ComputeHoverReadout(spec, st.hidden, L, L.xm.ToPixel(0.95), L.ym.ToPixel(9.9) + 200, 20)
          .found);
}

TEST_CASE("EllipsizeText: fits, keeps whole words, marks the cut", "[plot][layout]") {
  const MeasureText measure = [](const std::string& s) { return 8.0f * s.size(); };
  const std::string title = "Retrained on the saved targets (boxes over seeds)";
  CHECK(EllipsizeText(title, 8.0f * title.size(), measure) == title);  // fits exactly
  for (float w = 24; w < 8.0f * title.size(); w += 8) {
    const std::string s = EllipsizeText(title, w, measure);
    INFO(w << ": " << s);
    CHECK(measure(s) <= w);
    REQUIRE(s.size() >= 3);
    CHECK(s.substr(s.size() - 3) == "...");
    const std::string prefix = s.substr(0, s.size() - 3);
    CHECK(title.rfind(prefix, 0) == 0);  // a prefix of the title
    // ending with a whole word: the title goes on with a space or punctuation there
    if (!prefix.empty())
      CHECK(std::string(" ,:(-").find(title[prefix.size()]) != std::string::npos);
  }
  CHECK(EllipsizeText(title, 8.0f * 28, measure) == "Retrained on the saved...");
  CHECK(EllipsizeText(title, 8.0f * 11, measure) == "...");  // "Retrained" does not fit
  CHECK(EllipsizeText(title, 8.0f * 2, measure).empty());    // not even the dots
  // UTF-8 words stay whole
  const MeasureText per_char = [](const std::string& s) {
    float n = 0;
    for (unsigned char c : s) n += (c & 0xC0) != 0x80 ? 8.0f : 0.0f;
    return n;
  };
  const std::string greek = "\xce\xb8\xce\xb8 \xce\xb8\xce\xb8 \xce\xb8\xce\xb8";  // theta pairs
  CHECK(EllipsizeText(greek, 8.0f * 7, per_char) == "\xce\xb8\xce\xb8...");
}

TEST_CASE("an axis with its own tick labels shows those inside the limits, in order",
          "[plot][layout]") {
  PlotSpec spec;
  spec.x.label = "setting";
  spec.x.tick_labels = {{-1, "outside"}, {0, "10 / 200"}, {1, "10 / 2000"}, {2, "50 / 200"}};
  const MeasureText measure = [](const std::string& s) { return 8.0f * s.size(); };
  const PlotLayout L = ComputePlotLayout(spec, {{-0.5, 2.5}, {0, 1}}, 0, 0, 800, 500, 16, measure);
  REQUIRE(L.xticks.size() == 3);
  CHECK(L.xticks[0].value == 0);
  CHECK(L.xticks[0].label == "10 / 200");
  CHECK(L.xticks[2].label == "50 / 200");
  CHECK(L.yticks.size() >= 3);  // the other axis keeps automatic ticks
}
