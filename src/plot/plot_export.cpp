// SVG, PDF and CSV of plots. SVG and PDF are one drawing routine (DrawVectorPlot) on two
// canvases, laid out by the widget's ComputePlotLayout with cairo's text widths, and placed as
// the widget places text (DejaVu's ascent), so PNG, SVG and PDF agree.
//
// Sections: text and images | canvases (SVG, cairo) | the plot on a canvas | pages | CSV
#include "plot/plot_export.h"

#include <cairo-pdf.h>
#include <cairo.h>
#include <stb_image_write.h>  // implementation in Debian's libstb

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "core/round_trip.h"
#include "plot/colormap.h"
#include "plot/plot_layout.h"

namespace qscope::plot {
namespace {

// ---- text and images ----

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2f", v);
  return buf;
}

std::string Full(double v) {
  if (std::isnan(v)) return "nan";
  return FormatRoundTrip(v);
}

std::string Escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else if (c == '"')
      o += "&quot;";
    else
      o += c;
  }
  return o;
}

std::string Base64(const std::string& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const uint32_t v = (uint8_t(in[i]) << 16) | (uint8_t(in[i + 1]) << 8) | uint8_t(in[i + 2]);
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += k[(v >> 6) & 63];
    out += k[v & 63];
  }
  if (i + 1 == in.size()) {
    const uint32_t v = uint8_t(in[i]) << 16;
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == in.size()) {
    const uint32_t v = (uint8_t(in[i]) << 16) | (uint8_t(in[i + 1]) << 8);
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += k[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

void AppendBytes(void* context, void* data, int size) {
  static_cast<std::string*>(context)->append(static_cast<const char*>(data), size);
}

// An RGBA image (rows top to bottom) as PNG bytes, at zlib level 4 like the screenshots.
std::string EncodePng(int width, int height, const std::vector<uint8_t>& rgba) {
  stbi_write_png_compression_level = 4;
  std::string out;
  stbi_write_png_to_func(AppendBytes, &out, width, height, 4, rgba.data(), width * 4);
  return out;
}

// The colormapped grid as RGBA rows, top row = highest y (the same rule as the GPU pass).
std::vector<uint8_t> HeatmapRgba(const Series& s) {
  std::vector<uint8_t> pixels(static_cast<size_t>(s.nx) * s.ny * 4, 0);
  const Range cr = HeatmapColorRange(s);
  const AxisScale sc = s.color_log ? AxisScale::kLog : AxisScale::kLinear;
  const double a = AxisForward(cr.lo, sc), b = AxisForward(cr.hi, sc);
  for (int row = 0; row < s.ny; ++row) {
    for (int col = 0; col < s.nx; ++col) {
      const double v = AxisForward(s.grid[static_cast<size_t>(row) * s.nx + col], sc);
      if (!std::isfinite(v)) continue;
      const auto c = ColormapColor(s.colormap, (v - a) / (b - a));
      uint8_t* p = &pixels[(static_cast<size_t>(s.ny - 1 - row) * s.nx + col) * 4];
      for (int ch = 0; ch < 4; ++ch) p[ch] = c[ch];
    }
  }
  return pixels;
}

// DejaVu Sans (the font of every output): ImGui sizes a font by its line height (ascent -
// descent = kLineHeightEm em), SVG and cairo by its em; text is placed by its baseline, which
// the widget puts kAscentEm below the top of a line.
constexpr double kLineHeightEm = (1901.0 + 483.0) / 2048.0;
constexpr double kAscentEm = 1901.0 / 2048.0;
// A line of text centred on y has its baseline this many em below y.
constexpr double kCentreToBaselineEm = kAscentEm - kLineHeightEm / 2;

// ---- canvases (SVG, cairo) ----

using Points = std::vector<std::pair<double, double>>;

// The few primitives a plot needs, in page units; colours straight RGBA.
class Canvas {
 public:
  virtual ~Canvas() = default;
  virtual void PushClip(double x, double y, double w, double h) = 0;
  virtual void PopClip() = 0;
  // an open polyline (stroked) or, with `fill`, a closed polygon filled at `fill_alpha`
  virtual void Path(const Points& p, bool closed, const Color* fill, double fill_alpha,
                    const Color* stroke, double stroke_width, bool dashed) = 0;
  virtual void Circle(double cx, double cy, double r, const Color* fill, const Color* stroke,
                      double stroke_width) = 0;
  // `anchor` -1: starts at x, 0: centred on x, 1: ends at x; y is the baseline. `vertical`:
  // rotated 90 degrees counter-clockwise about (x, y).
  virtual void Text(double x, double y, const std::string& text, double em, int anchor,
                    bool vertical, const Color& color) = 0;
  // RGBA rows top to bottom, stretched over the rectangle without smoothing
  virtual void Image(double x, double y, double w, double h, int nx, int ny,
                     const std::vector<uint8_t>& rgba) = 0;

  void Line(double ax, double ay, double bx, double by, const Color& c, double width,
            bool dashed = false) {
    Path({{ax, ay}, {bx, by}}, false, nullptr, 0, &c, width, dashed);
  }
  void Rect(double x, double y, double w, double h, const Color* fill, double fill_alpha,
            const Color* stroke, double stroke_width) {
    Path({{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}}, true, fill, fill_alpha, stroke,
         stroke_width, false);
  }
};

class SvgCanvas final : public Canvas {
 public:
  explicit SvgCanvas(std::ostringstream* o) : o_(*o) {}
  void PushClip(double x, double y, double w, double h) override {
    const int id = next_clip_++;
    o_ << "<clipPath id=\"clip" << id << "\"><rect x=\"" << Num(x) << "\" y=\"" << Num(y)
       << "\" width=\"" << Num(w) << "\" height=\"" << Num(h) << "\"/></clipPath>\n"
       << "<g clip-path=\"url(#clip" << id << ")\">\n";
  }
  void PopClip() override { o_ << "</g>\n"; }
  void Path(const Points& p, bool closed, const Color* fill, double fill_alpha, const Color* stroke,
            double stroke_width, bool dashed) override {
    if (p.empty()) return;
    {
      o_ << '<' << (closed ? "polygon" : "polyline") << " points=\"";
      for (const auto& q : p) o_ << Num(q.first) << ',' << Num(q.second) << ' ';
      o_ << '"';
    }
    Paint(fill, fill_alpha, stroke, stroke_width);
    if (dashed)
      o_ << " stroke-dasharray=\"" << Num(4 * stroke_width) << ',' << Num(4 * stroke_width) << '"';
    if (!closed) o_ << " stroke-linejoin=\"round\" stroke-linecap=\"butt\"";
    o_ << "/>\n";
  }
  void Circle(double cx, double cy, double r, const Color* fill, const Color* stroke,
              double stroke_width) override {
    o_ << "<circle cx=\"" << Num(cx) << "\" cy=\"" << Num(cy) << "\" r=\"" << Num(r) << '"';
    Paint(fill, 1, stroke, stroke_width);
    o_ << "/>\n";
  }
  void Text(double x, double y, const std::string& text, double em, int anchor, bool vertical,
            const Color& color) override {
    o_ << "<text x=\"" << Num(x) << "\" y=\"" << Num(y) << "\" font-size=\"" << Num(em) << '"';
    if (anchor == 0) o_ << " text-anchor=\"middle\"";
    if (anchor > 0) o_ << " text-anchor=\"end\"";
    if (vertical) o_ << " transform=\"rotate(-90 " << Num(x) << ' ' << Num(y) << ")\"";
    if (color.ToHex() != "#141414") o_ << " fill=\"" << color.ToHex() << '"';
    o_ << '>' << Escape(text) << "</text>\n";
  }
  void Image(double x, double y, double w, double h, int nx, int ny,
             const std::vector<uint8_t>& rgba) override {
    o_ << "<image x=\"" << Num(x) << "\" y=\"" << Num(y) << "\" width=\"" << Num(w)
       << "\" height=\"" << Num(h)
       << "\" preserveAspectRatio=\"none\" style=\"image-rendering:pixelated\" "
          "xlink:href=\"data:image/png;base64,"
       << Base64(EncodePng(nx, ny, rgba)) << "\"/>\n";
  }

 private:
  void Paint(const Color* fill, double fill_alpha, const Color* stroke, double stroke_width) {
    if (fill) {
      o_ << " fill=\"" << fill->ToHex() << '"';
      if (fill_alpha * fill->a < 1) o_ << " fill-opacity=\"" << Num(fill_alpha * fill->a) << '"';
    } else {
      o_ << " fill=\"none\"";
    }
    if (stroke) {
      o_ << " stroke=\"" << stroke->ToHex() << "\" stroke-width=\"" << Num(stroke_width) << '"';
      if (stroke->a < 1) o_ << " stroke-opacity=\"" << Num(stroke->a) << '"';
    }
  }
  std::ostringstream& o_;
  int next_clip_ = 0;
};

// The cairo font every vector output and measurement uses: DejaVu Sans, unhinted metrics so
// widths scale with the size.
void SelectFont(cairo_t* cr, double em) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_font_options_t* fo = cairo_font_options_create();
  cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
  cairo_set_font_options(cr, fo);
  cairo_font_options_destroy(fo);
  cairo_set_font_size(cr, em);
}

class CairoCanvas final : public Canvas {
 public:
  explicit CairoCanvas(cairo_t* cr) : cr_(cr) {}
  void PushClip(double x, double y, double w, double h) override {
    cairo_save(cr_);
    cairo_rectangle(cr_, x, y, w, h);
    cairo_clip(cr_);
  }
  void PopClip() override { cairo_restore(cr_); }
  void Path(const Points& p, bool closed, const Color* fill, double fill_alpha, const Color* stroke,
            double stroke_width, bool dashed) override {
    if (p.empty()) return;
    cairo_new_path(cr_);
    cairo_move_to(cr_, p[0].first, p[0].second);
    for (size_t i = 1; i < p.size(); ++i) cairo_line_to(cr_, p[i].first, p[i].second);
    if (closed) cairo_close_path(cr_);
    if (fill) {
      cairo_set_source_rgba(cr_, fill->r, fill->g, fill->b, fill->a * fill_alpha);
      if (stroke) {
        cairo_fill_preserve(cr_);
      } else {
        cairo_fill(cr_);
      }
    }
    if (stroke) {
      cairo_set_source_rgba(cr_, stroke->r, stroke->g, stroke->b, stroke->a);
      cairo_set_line_width(cr_, stroke_width);
      cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
      cairo_set_line_cap(cr_, CAIRO_LINE_CAP_BUTT);
      const double dash = 4 * stroke_width;
      cairo_set_dash(cr_, &dash, dashed ? 1 : 0, 0);
      cairo_stroke(cr_);
    }
    cairo_new_path(cr_);
  }
  void Circle(double cx, double cy, double r, const Color* fill, const Color* stroke,
              double stroke_width) override {
    cairo_new_path(cr_);
    cairo_arc(cr_, cx, cy, r, 0, 2 * M_PI);
    if (fill) {
      cairo_set_source_rgba(cr_, fill->r, fill->g, fill->b, fill->a);
      stroke ? cairo_fill_preserve(cr_) : cairo_fill(cr_);
    }
    if (stroke) {
      cairo_set_source_rgba(cr_, stroke->r, stroke->g, stroke->b, stroke->a);
      cairo_set_line_width(cr_, stroke_width);
      cairo_set_dash(cr_, nullptr, 0, 0);
      cairo_stroke(cr_);
    }
    cairo_new_path(cr_);
  }
  void Text(double x, double y, const std::string& text, double em, int anchor, bool vertical,
            const Color& color) override {
    SelectFont(cr_, em);
    cairo_text_extents_t e;
    cairo_text_extents(cr_, text.c_str(), &e);
    const double shift = anchor < 0 ? 0 : anchor == 0 ? e.x_advance / 2 : e.x_advance;
    cairo_save(cr_);
    cairo_translate(cr_, x, y);
    if (vertical) cairo_rotate(cr_, -M_PI / 2);
    cairo_move_to(cr_, -shift, 0);
    cairo_set_source_rgba(cr_, color.r, color.g, color.b, color.a);
    cairo_show_text(cr_, text.c_str());
    cairo_restore(cr_);
    cairo_new_path(cr_);
  }
  void Image(double x, double y, double w, double h, int nx, int ny,
             const std::vector<uint8_t>& rgba) override {
    if (nx <= 0 || ny <= 0) return;
    cairo_surface_t* img = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, nx, ny);
    cairo_surface_flush(img);
    unsigned char* data = cairo_image_surface_get_data(img);
    const int stride = cairo_image_surface_get_stride(img);
    for (int r = 0; r < ny; ++r) {
      for (int c = 0; c < nx; ++c) {
        const uint8_t* p = &rgba[(static_cast<size_t>(r) * nx + c) * 4];
        const uint32_t a = p[3];
        // premultiplied native-endian ARGB
        const uint32_t v =
            (a << 24) | ((p[0] * a / 255) << 16) | ((p[1] * a / 255) << 8) | (p[2] * a / 255);
        std::memcpy(data + static_cast<size_t>(r) * stride + c * 4, &v, 4);
      }
    }
    cairo_surface_mark_dirty(img);
    cairo_save(cr_);
    cairo_translate(cr_, x, y);
    cairo_scale(cr_, w / nx, h / ny);
    cairo_set_source_surface(cr_, img, 0, 0);
    cairo_pattern_set_filter(cairo_get_source(cr_), CAIRO_FILTER_NEAREST);
    cairo_rectangle(cr_, 0, 0, nx, ny);
    cairo_fill(cr_);
    cairo_restore(cr_);
    cairo_surface_destroy(img);
  }

 private:
  cairo_t* cr_;
};

// ---- the plot on a canvas ----

const Color kInk{30 / 255.0f, 30 / 255.0f, 30 / 255.0f, 1};
const Color kText{20 / 255.0f, 20 / 255.0f, 20 / 255.0f, 1};
const Color kGrid{232 / 255.0f, 232 / 255.0f, 232 / 255.0f, 1};
const Color kWhite{1, 1, 1, 1};
const Color kHiddenGrey{190 / 255.0f, 190 / 255.0f, 190 / 255.0f, 1};

// What one plot's drawing needs: the canvas, the layout, the text size (em) and the size of
// one Series::line_width unit.
struct VectorFrame {
  Canvas& c;
  const PlotLayout& L;
  double em;
  double unit;
};

// The widget's markers (plot_items.cpp DrawMarker), same shapes and proportions.
void VectorMarker(const VectorFrame& f, double x, double y, Marker m, double r, const Color& col,
                  double stroke) {
  Canvas& c = f.c;
  switch (m) {
    case Marker::kNone:
      break;
    case Marker::kCircle:
      c.Circle(x, y, r, &col, nullptr, 0);
      break;
    case Marker::kSquare:
      c.Rect(x - r, y - r, 2 * r, 2 * r, &col, 1, nullptr, 0);
      break;
    case Marker::kDiamond:
      c.Path({{x, y - 1.3 * r}, {x + 1.3 * r, y}, {x, y + 1.3 * r}, {x - 1.3 * r, y}}, true, &col,
             1, nullptr, 0, false);
      break;
    case Marker::kTriangle:
      c.Path({{x, y - 1.3 * r}, {x + 1.2 * r, y + 0.8 * r}, {x - 1.2 * r, y + 0.8 * r}}, true, &col,
             1, nullptr, 0, false);
      break;
    case Marker::kCross:
      c.Line(x - r, y - r, x + r, y + r, col, stroke);
      c.Line(x - r, y + r, x + r, y - r, col, stroke);
      break;
    case Marker::kPlus:
      c.Line(x - r, y, x + r, y, col, stroke);
      c.Line(x, y - r, x, y + r, col, stroke);
      break;
  }
}

void VectorMarkers(const VectorFrame& f, const Series& s, Marker m) {
  const AxisMap& ym = YMapOf(f.L, s);
  const double r = s.marker_size * f.unit, stroke = std::max(0.25, s.line_width * f.unit);
  for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
    const double px = f.L.xm.ToPixel(s.x[i]), py = ym.ToPixel(s.y[i]);
    if (!std::isfinite(px) || !std::isfinite(py)) continue;
    VectorMarker(f, px, py, m, r, s.color, stroke);
  }
}

// A line as polylines, a band as polygons (lower curve, then the upper one backwards); NaN
// splits both into pieces.
void VectorLineOrBand(const VectorFrame& f, const Series& s) {
  const AxisMap& xm = f.L.xm;
  const AxisMap& ym = YMapOf(f.L, s);
  const size_t n = std::min(s.x.size(), s.y.size());
  std::vector<Points> pieces(1), upper(1);
  for (size_t i = 0; i < n; ++i) {
    const double px = xm.ToPixel(s.x[i]), py = ym.ToPixel(s.y[i]);
    const double pu = s.kind == SeriesKind::kBand && i < s.y2.size() ? ym.ToPixel(s.y2[i]) : 0;
    if (!std::isfinite(px) || !std::isfinite(py) || !std::isfinite(pu)) {
      if (!pieces.back().empty()) {
        pieces.emplace_back();
        upper.emplace_back();
      }
      continue;
    }
    pieces.back().push_back({px, py});
    upper.back().push_back({px, pu});
  }
  for (size_t k = 0; k < pieces.size(); ++k) {
    if (pieces[k].empty()) continue;
    if (s.kind == SeriesKind::kLine) {
      if (pieces[k].size() == 1) {
        f.c.Circle(pieces[k][0].first, pieces[k][0].second, s.line_width * f.unit / 2, &s.color,
                   nullptr, 0);
      } else {
        f.c.Path(pieces[k], false, nullptr, 0, &s.color, s.line_width * f.unit, false);
      }
    } else {
      Points poly = pieces[k];
      poly.insert(poly.end(), upper[k].rbegin(), upper[k].rend());
      f.c.Path(poly, true, &s.color, 0.25, nullptr, 0, false);
    }
  }
  if (s.kind == SeriesKind::kLine && s.marker != Marker::kNone) VectorMarkers(f, s, s.marker);
}

void VectorBoxes(const VectorFrame& f, const Series& s) {
  const AxisMap& xm = f.L.xm;
  const AxisMap& ym = YMapOf(f.L, s);
  const double w = std::max(0.25, s.line_width * f.unit);
  const Color dark{s.color.r * 0.5f, s.color.g * 0.5f, s.color.b * 0.5f, 1};
  for (size_t g = 0; g < std::min(s.x.size(), s.groups.size()); ++g) {
    const BoxStats b = ComputeBoxStats(s.groups[g]);
    if (b.count == 0) continue;
    const double xl = xm.ToPixel(s.x[g] - s.box_width / 2),
                 xr = xm.ToPixel(s.x[g] + s.box_width / 2), xc = xm.ToPixel(s.x[g]);
    const double xq0 = xm.ToPixel(s.x[g] - s.box_width / 4),
                 xq1 = xm.ToPixel(s.x[g] + s.box_width / 4);
    f.c.Rect(xl, ym.ToPixel(b.q3), xr - xl, ym.ToPixel(b.q1) - ym.ToPixel(b.q3), &s.color, 0.35,
             &s.color, w);
    f.c.Line(xc, ym.ToPixel(b.q3), xc, ym.ToPixel(b.whisker_hi), s.color, w);
    f.c.Line(xc, ym.ToPixel(b.q1), xc, ym.ToPixel(b.whisker_lo), s.color, w);
    f.c.Line(xq0, ym.ToPixel(b.whisker_hi), xq1, ym.ToPixel(b.whisker_hi), s.color, w);
    f.c.Line(xq0, ym.ToPixel(b.whisker_lo), xq1, ym.ToPixel(b.whisker_lo), s.color, w);
    f.c.Line(xl, ym.ToPixel(b.median), xr, ym.ToPixel(b.median), dark, 2 * f.unit);
    for (double v : b.outliers) f.c.Circle(xc, ym.ToPixel(v), 2.5 * f.unit, nullptr, &s.color, w);
  }
}

void VectorSeries(const VectorFrame& f, const PlotSpec& spec, const PlotState& state) {
  const PlotLayout& L = f.L;
  f.c.PushClip(L.plot_x0, L.plot_y0, L.plot_x1 - L.plot_x0, L.plot_y1 - L.plot_y0);
  for (const Series& s : spec.series) {
    if (!s.name.empty() && state.hidden.count(s.name)) continue;
    switch (s.kind) {
      case SeriesKind::kHeatmap: {
        if (s.nx <= 0 || s.ny <= 0) break;
        const AxisMap& ym = YMapOf(L, s);
        const double x0 = L.xm.ToPixel(s.grid_x.lo), x1 = L.xm.ToPixel(s.grid_x.hi);
        const double y0 = ym.ToPixel(s.grid_y.hi), y1 = ym.ToPixel(s.grid_y.lo);
        f.c.Image(x0, y0, x1 - x0, y1 - y0, s.nx, s.ny, HeatmapRgba(s));
        break;
      }
      case SeriesKind::kLine:
      case SeriesKind::kBand:
        VectorLineOrBand(f, s);
        break;
      case SeriesKind::kScatter:
        VectorMarkers(f, s, s.marker == Marker::kNone ? Marker::kCircle : s.marker);
        break;
      case SeriesKind::kBoxes:
        VectorBoxes(f, s);
        break;
      case SeriesKind::kHLine: {
        const double y = YMapOf(L, s).ToPixel(s.value);
        f.c.Line(L.plot_x0, y, L.plot_x1, y, s.color, s.line_width * f.unit, s.dashed);
        break;
      }
      case SeriesKind::kVLine: {
        const double x = L.xm.ToPixel(s.value);
        f.c.Line(x, L.plot_y0, x, L.plot_y1, s.color, s.line_width * f.unit, s.dashed);
        break;
      }
    }
  }
  f.c.PopClip();
}

// Frame, ticks, labels, title and the right axis, where the widget puts them (plot_axes.cpp).
void VectorAxes(const VectorFrame& f, const PlotSpec& spec) {
  const PlotLayout& L = f.L;
  Canvas& c = f.c;
  const double fs = L.font_px, em = f.em, base = kCentreToBaselineEm * em;
  const double thin = std::max(0.25, 0.6 * f.unit);
  c.Rect(L.plot_x0, L.plot_y0, L.plot_x1 - L.plot_x0, L.plot_y1 - L.plot_y0, nullptr, 0, &kInk,
         thin);
  for (const Tick& t : L.xticks) {
    const double x = L.xm.ToPixel(t.value);
    c.Line(x, L.plot_y1, x, L.plot_y1 + L.tick_len, kInk, thin);
    c.Text(x, L.plot_y1 + L.tick_len + L.label_gap + kAscentEm * em, t.label, em, 0, false, kInk);
  }
  for (const Tick& t : L.yticks) {
    const double y = L.ym.ToPixel(t.value);
    c.Line(L.plot_x0 - L.tick_len, y, L.plot_x0, y, kInk, thin);
    c.Text(L.plot_x0 - L.tick_len - L.label_gap, y + base, t.label, em, 1, false, kInk);
  }
  if (L.has_y2) {
    for (const Tick& t : L.y2ticks) {
      const double y = L.ym2.ToPixel(t.value);
      c.Line(L.plot_x1, y, L.plot_x1 + L.tick_len, y, kInk, thin);
      c.Text(L.plot_x1 + L.tick_len + L.label_gap + 1, y + base, t.label, em, -1, false, kInk);
    }
    if (!spec.y2.label.empty())
      c.Text(L.y2label_x + base, (L.plot_y0 + L.plot_y1) / 2, spec.y2.label, em, 0, true, kInk);
  }
  if (!spec.x.label.empty()) {
    c.Text((L.plot_x0 + L.plot_x1) / 2, L.y1 - std::round(0.5 * fs) - fs + kAscentEm * em,
           spec.x.label, em, 0, false, kInk);
  }
  if (!L.y_label.empty())
    c.Text(L.x0 + std::round(0.5 * fs) + fs / 2 + base, L.y_label_cy, L.y_label, em, 0, true, kInk);
  if (!spec.title.empty()) {
    c.Text((L.plot_x0 + L.plot_x1) / 2, L.y0 + std::round(0.5 * fs) + kAscentEm * 1.3 * em,
           spec.title, 1.3 * em, 0, false, kInk);
  }
}

void VectorColorbar(const VectorFrame& f, const PlotSpec& spec) {
  const PlotLayout& L = f.L;
  if (!L.has_colorbar) return;
  const Series& h = spec.series[L.colorbar_series];
  std::vector<uint8_t> ramp(256 * 4);
  for (int i = 0; i < 256; ++i) {
    const auto col = ColormapColor(h.colormap, (255 - i) / 255.0);  // top row = high
    for (int ch = 0; ch < 4; ++ch) ramp[i * 4 + ch] = col[ch];
  }
  const double fs = L.font_px, base = kCentreToBaselineEm * f.em;
  const double thin = std::max(0.25, 0.6 * f.unit);
  f.c.Image(L.colorbar_x0, L.plot_y0, L.colorbar_x1 - L.colorbar_x0, L.plot_y1 - L.plot_y0, 1, 256,
            ramp);
  f.c.Rect(L.colorbar_x0, L.plot_y0, L.colorbar_x1 - L.colorbar_x0, L.plot_y1 - L.plot_y0, nullptr,
           0, &kInk, thin);
  double widest = 0;
  for (const Tick& t : L.colorbar_ticks) {
    const double y = L.colorbar_map.ToPixel(t.value);
    f.c.Line(L.colorbar_x1, y, L.colorbar_x1 + L.tick_len, y, kInk, thin);
    f.c.Text(L.colorbar_x1 + L.tick_len + L.label_gap, y + base, t.label, f.em, -1, false, kInk);
    widest = std::max(widest, static_cast<double>(VectorTextWidth(t.label, f.em)));
  }
  if (!spec.colorbar_label.empty()) {
    f.c.Text(L.colorbar_x1 + L.tick_len + L.label_gap + widest + fs + base,
             (L.plot_y0 + L.plot_y1) / 2, spec.colorbar_label, f.em, 0, true, kInk);
  }
}

// The layout's legend, boxed, with each series' line, marker or patch (plot_axes.cpp).
void VectorLegend(const VectorFrame& f, const PlotSpec& spec, const PlotState& state) {
  const LegendLayout& lg = f.L.legend;
  if (!lg.shown) return;
  const Color border{160 / 255.0f, 160 / 255.0f, 160 / 255.0f, 1};
  const double thin = std::max(0.25, 0.6 * f.unit), fs = f.L.font_px;
  f.c.Rect(lg.x0, lg.y0, lg.x1 - lg.x0, lg.y1 - lg.y0, &kWhite, 0.9, &border, thin);
  for (const LegendLayout::Row& r : lg.rows) {
    const Series& s = spec.series[r.series];
    const bool vis = s.name.empty() || !state.hidden.count(s.name);
    const Color col = vis ? s.color : kHiddenGrey;
    const double cy = (r.y0 + r.y1) / 2, sx0 = r.x0 + lg.pad, sx1 = sx0 + lg.swatch_w;
    const double stroke = std::max(0.25, s.line_width * f.unit);
    switch (s.kind) {
      case SeriesKind::kScatter:
        VectorMarker(f, (sx0 + sx1) / 2, cy, s.marker == Marker::kNone ? Marker::kCircle : s.marker,
                     s.marker_size * f.unit, col, stroke);
        break;
      case SeriesKind::kBand:
      case SeriesKind::kBoxes:
      case SeriesKind::kHeatmap:
        f.c.Rect(sx0, cy - 0.3 * fs, sx1 - sx0, 0.6 * fs, &col, vis ? 0.4 : 1, nullptr, 0);
        break;
      default:
        f.c.Line(sx0, cy, sx1, cy, col, stroke, s.dashed);
        if (s.marker != Marker::kNone)
          VectorMarker(f, (sx0 + sx1) / 2, cy, s.marker, s.marker_size * f.unit, col, stroke);
        break;
    }
    const Color text = vis ? kText : Color{160 / 255.0f, 160 / 255.0f, 160 / 255.0f, 1};
    f.c.Text(sx1 + lg.pad, cy + kCentreToBaselineEm * f.em, s.name, f.em, -1, false, text);
  }
}

// Lays out and draws one panel: limits fitted as the widget fits them.
void DrawVectorPlot(Canvas& c, const VectorPanel& p, double em, double unit) {
  PlotState state = *p.state;
  if (state.auto_fit)
    DataRanges(*p.spec, state.hidden, &state.limits.x, &state.limits.y, &state.y2_limits);
  if (!state.limits.x.Valid()) state.limits.x = {0, 1};
  if (!state.limits.y.Valid()) state.limits.y = {0, 1};
  if (!state.y2_limits.Valid()) state.y2_limits = {0, 1};
  const MeasureText measure = [em](const std::string& t) { return VectorTextWidth(t, em); };
  const PlotLayout L =
      ComputePlotLayout(*p.spec, state, static_cast<float>(p.x), static_cast<float>(p.y),
                        static_cast<float>(p.x + p.width), static_cast<float>(p.y + p.height),
                        static_cast<float>(em * kLineHeightEm), measure);
  const VectorFrame f{c, L, em, unit};
  c.Rect(L.plot_x0, L.plot_y0, L.plot_x1 - L.plot_x0, L.plot_y1 - L.plot_y0, &kWhite, 1, nullptr,
         0);
  const double thin = std::max(0.25, 0.6 * unit);
  for (const Tick& t : L.xticks) {
    const double x = L.xm.ToPixel(t.value);
    c.Line(x, L.plot_y0, x, L.plot_y1, kGrid, thin);
  }
  for (const Tick& t : L.yticks) {
    const double y = L.ym.ToPixel(t.value);
    c.Line(L.plot_x0, y, L.plot_x1, y, kGrid, thin);
  }
  VectorSeries(f, *p.spec, state);
  VectorAxes(f, *p.spec);
  VectorColorbar(f, *p.spec);
  VectorLegend(f, *p.spec, state);
}

cairo_status_t AppendCairo(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

// ---- pages ----

float VectorTextWidth(const std::string& text, double font_size) {
  // one measuring context per thread (cairo contexts are not thread-safe)
  thread_local std::unique_ptr<cairo_surface_t, void (*)(cairo_surface_t*)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_A8, 1, 1), cairo_surface_destroy);
  thread_local std::unique_ptr<cairo_t, void (*)(cairo_t*)> cr(cairo_create(surface.get()),
                                                               cairo_destroy);
  SelectFont(cr.get(), font_size);
  cairo_text_extents_t e;
  cairo_text_extents(cr.get(), text.c_str(), &e);
  return static_cast<float>(e.x_advance);
}

std::string PageToSvg(const VectorPage& page) {
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" ";
  if (page.physical) {
    o << "width=\"" << Num(page.width / 72) << "in\" height=\"" << Num(page.height / 72) << "in\" ";
  } else {
    o << "width=\"" << Num(page.width) << "\" height=\"" << Num(page.height) << "\" ";
  }
  o << "viewBox=\"0 0 " << Num(page.width) << ' ' << Num(page.height)
    << "\" font-family=\"DejaVu Sans, sans-serif\" font-size=\"" << Num(page.font_size)
    << "\" fill=\"#141414\">\n";
  if (page.physical) o << "<!-- 1 user unit = 1 pt: font sizes are in points -->\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  SvgCanvas canvas(&o);
  for (const VectorPanel& p : page.panels) {
    o << "<g>\n";
    DrawVectorPlot(canvas, p, page.font_size, page.stroke_scale);
    o << "</g>\n";
  }
  o << "</svg>\n";
  return o.str();
}

std::string PageToPdf(const VectorPage& page) {
  std::string out;
  cairo_surface_t* surface =
      cairo_pdf_surface_create_for_stream(AppendCairo, &out, page.width, page.height);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  {
    CairoCanvas canvas(cr);
    for (const VectorPanel& p : page.panels)
      DrawVectorPlot(canvas, p, page.font_size, page.stroke_scale);
  }
  const cairo_status_t status = cairo_status(cr);
  cairo_destroy(cr);
  cairo_surface_finish(surface);
  const cairo_status_t surface_status = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS || surface_status != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(
        std::string("PDF export: cairo failed: ") +
        cairo_status_to_string(status != CAIRO_STATUS_SUCCESS ? status : surface_status));
  }
  return out;
}

std::string PlotToSvg(const PlotSpec& spec, const PlotState& state, int width, int height) {
  VectorPage page;
  page.width = width;
  page.height = height;
  page.font_size = 12.0 * width / 640.0 / kLineHeightEm * 1.0;
  page.stroke_scale = page.font_size * kLineHeightEm / 16.0;
  page.panels.push_back(
      {&spec, &state, 0, 0, static_cast<double>(width), static_cast<double>(height)});
  return PageToSvg(page);
}

// ---- CSV ----

std::string PlotToCsv(const PlotSpec& spec) {
  std::ostringstream o;
  o << "series,kind,i,x,y,value\n";
  static const char* kKinds[] = {"line", "scatter", "band", "boxes", "hline", "vline", "heatmap"};
  for (size_t si = 0; si < spec.series.size(); ++si) {
    const Series& s = spec.series[si];
    std::string name = s.name.empty() ? "series" + std::to_string(si) : s.name;
    if (name.find_first_of(",\"\n") != std::string::npos) {
      std::string q = "\"";
      for (char c : name) q += c == '"' ? std::string("\"\"") : std::string(1, c);
      name = q + "\"";
    }
    const char* kind = kKinds[static_cast<int>(s.kind)];
    switch (s.kind) {
      case SeriesKind::kLine:
      case SeriesKind::kScatter:
        for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
          o << name << ',' << kind << ',' << i << ',' << Full(s.x[i]) << ',' << Full(s.y[i])
            << ",\n";
        break;
      case SeriesKind::kBand:
        for (size_t i = 0; i < std::min({s.x.size(), s.y.size(), s.y2.size()}); ++i)
          o << name << ',' << kind << ',' << i << ',' << Full(s.x[i]) << ',' << Full(s.y[i]) << ','
            << Full(s.y2[i]) << '\n';
        break;
      case SeriesKind::kBoxes: {
        size_t i = 0;
        for (size_t g = 0; g < std::min(s.x.size(), s.groups.size()); ++g)
          for (double v : s.groups[g])
            o << name << ',' << kind << ',' << i++ << ',' << Full(s.x[g]) << ',' << Full(v)
              << ",\n";
        break;
      }
      case SeriesKind::kHLine:
        o << name << ',' << kind << ",0,," << Full(s.value) << ",\n";
        break;
      case SeriesKind::kVLine:
        o << name << ',' << kind << ",0," << Full(s.value) << ",,\n";
        break;
      case SeriesKind::kHeatmap:
        for (int r = 0; r < s.ny; ++r)
          for (int c = 0; c < s.nx; ++c) {
            const double x = s.grid_x.lo + (c + 0.5) * (s.grid_x.hi - s.grid_x.lo) / s.nx;
            const double y = s.grid_y.lo + (r + 0.5) * (s.grid_y.hi - s.grid_y.lo) / s.ny;
            o << name << ',' << kind << ',' << (static_cast<size_t>(r) * s.nx + c) << ',' << Full(x)
              << ',' << Full(y) << ',' << Full(s.grid[static_cast<size_t>(r) * s.nx + c]) << '\n';
          }
        break;
    }
  }
  return o.str();
}

}  // namespace qscope::plot
