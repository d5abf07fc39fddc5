// The plot widget's series: each kind drawn on the window's draw list, decimated per pixel
// column (plot_geometry.h) so 10,000 points cost what the pixels cost.
//
// Sections: primitives | heat maps and bands | lines and scatter | boxes | reference lines |
// DrawSeries
#include <algorithm>
#include <cmath>

#include "plot/plot_geometry.h"
#include "plot/plot_layout.h"
#include "plot/plot_widget_internal.h"

namespace qscope::plot {

// ---- primitives ----
ImU32 WithAlpha(const Color& c, float a) { return Color{c.r, c.g, c.b, c.a * a}.ToImU32(); }

void DrawMarker(ImDrawList* dl, ImVec2 p, Marker m, float r, ImU32 col, float stroke) {
  switch (m) {
    case Marker::kNone:
      break;
    case Marker::kCircle:
      dl->AddCircleFilled(p, r, col, r < 3 ? 8 : 12);
      break;
    case Marker::kSquare:
      dl->AddRectFilled(ImVec2(p.x - r, p.y - r), ImVec2(p.x + r, p.y + r), col);
      break;
    case Marker::kDiamond:
      dl->AddQuadFilled(ImVec2(p.x, p.y - r * 1.3f), ImVec2(p.x + r * 1.3f, p.y),
                        ImVec2(p.x, p.y + r * 1.3f), ImVec2(p.x - r * 1.3f, p.y), col);
      break;
    case Marker::kTriangle:
      dl->AddTriangleFilled(ImVec2(p.x, p.y - r * 1.3f), ImVec2(p.x + r * 1.2f, p.y + r * 0.8f),
                            ImVec2(p.x - r * 1.2f, p.y + r * 0.8f), col);
      break;
    case Marker::kCross:
      dl->AddLine(ImVec2(p.x - r, p.y - r), ImVec2(p.x + r, p.y + r), col, stroke);
      dl->AddLine(ImVec2(p.x - r, p.y + r), ImVec2(p.x + r, p.y - r), col, stroke);
      break;
    case Marker::kPlus:
      dl->AddLine(ImVec2(p.x - r, p.y), ImVec2(p.x + r, p.y), col, stroke);
      dl->AddLine(ImVec2(p.x, p.y - r), ImVec2(p.x, p.y + r), col, stroke);
      break;
  }
}

namespace {
void DashedLine(ImDrawList* dl, ImVec2 a, ImVec2 b, ImU32 col, float w, float dash) {
  const float len = std::hypot(b.x - a.x, b.y - a.y);
  if (len <= 0) return;
  const ImVec2 d((b.x - a.x) / len, (b.y - a.y) / len);
  for (float t = 0; t < len; t += 2 * dash) {
    const float e = std::min(len, t + dash);
    dl->AddLine(ImVec2(a.x + d.x * t, a.y + d.y * t), ImVec2(a.x + d.x * e, a.y + d.y * e), col, w);
  }
}

}  // namespace

void AddVerticalText(ImDrawList* dl, ImVec2 center, ImU32 col, const char* text) {
  const ImVec2 size = ImGui::CalcTextSize(text);
  // AddText culls glyphs outside the clip rect before we rotate them: clip to a square that
  // holds both the unrotated and the rotated text instead
  const float r = std::max(size.x, size.y) / 2 + 2;
  dl->PushClipRect(ImVec2(center.x - r, center.y - r), ImVec2(center.x + r, center.y + r), false);
  const int begin = dl->VtxBuffer.Size;
  dl->AddText(ImVec2(center.x - size.x / 2, center.y - size.y / 2), col, text);
  for (int i = begin; i < dl->VtxBuffer.Size; ++i) {
    ImVec2& p = dl->VtxBuffer[i].pos;
    const float dx = p.x - center.x, dy = p.y - center.y;
    p = ImVec2(center.x + dy, center.y - dx);
  }
  dl->PopClipRect();
}

bool Visible(const Series& s, const PlotState& st) {
  return s.name.empty() || !st.hidden.count(s.name);
}

namespace {

// Everything one series' drawing needs besides the series.
struct SeriesFrame {
  ImDrawList* dl;
  const PlotLayout& L;
  float scale;
};

// ---- heat maps and bands ----

void DrawHeatmap(const SeriesFrame& f, const Series& s, uint64_t texture_key,
                 PlotContext::Memory& memory) {
  if (s.nx <= 0 || s.ny <= 0) return;
  HeatmapTexture* tex = memory.HeatTexture(texture_key, s.grid, s.nx, s.ny, HeatmapColorRange(s),
                                           s.colormap, s.color_log);
  if (!tex) return;
  const float px0 = static_cast<float>(f.L.xm.ToPixel(s.grid_x.lo)),
              px1 = static_cast<float>(f.L.xm.ToPixel(s.grid_x.hi));
  const float py0 = static_cast<float>(YMapOf(f.L, s).ToPixel(s.grid_y.hi)),
              py1 = static_cast<float>(YMapOf(f.L, s).ToPixel(s.grid_y.lo));
  // the texture's row 0 is the lowest y: v = 1 at the top
  f.dl->AddImage(tex->texture_id(), ImVec2(px0, py0), ImVec2(px1, py1), ImVec2(0, 1), ImVec2(1, 0));
}

void DrawBand(const SeriesFrame& f, const Series& s) {
  ImDrawList* dl = f.dl;
  const size_t n = std::min({s.x.size(), s.y.size(), s.y2.size()});
  const ImDrawListFlags flags = dl->Flags;
  dl->Flags &= ~ImDrawListFlags_AntiAliasedFill;  // no seams between the band's quads
  const ImU32 fill = WithAlpha(s.color, 0.25f);
  for (const auto& piece :
       DecimateBand(s.x.data(), s.y.data(), s.y2.data(), n, f.L.xm, YMapOf(f.L, s))) {
    if (piece.size() == 1) {
      dl->AddRectFilled(ImVec2(piece[0].x, piece[0].y_top),
                        ImVec2(piece[0].x + 1, piece[0].y_bottom), fill);
    }
    for (size_t i = 0; i + 1 < piece.size(); ++i) {
      const BandColumn& a = piece[i];
      const BandColumn& b = piece[i + 1];
      dl->AddQuadFilled(ImVec2(a.x, a.y_top), ImVec2(b.x, b.y_top), ImVec2(b.x, b.y_bottom),
                        ImVec2(a.x, a.y_bottom), fill);
    }
  }
  dl->Flags = flags;
}

// ---- lines and scatter ----

// Markers at the first point of every occupied pixel inside the data area grown by `margin`.
void DrawMarkers(const SeriesFrame& f, const Series& s, Marker m, float r, float margin) {
  const AxisMap& xm = f.L.xm;
  const AxisMap& ym = YMapOf(f.L, s);
  const ImU32 col = s.color.ToImU32();
  const size_t n = std::min(s.x.size(), s.y.size());
  const float stroke = std::max(1.0f, s.line_width * f.scale);
  for (size_t i :
       DecimateScatter(s.x.data(), s.y.data(), n, xm, ym, f.L.plot_x0 - margin,
                       f.L.plot_y0 - margin, f.L.plot_x1 + margin, f.L.plot_y1 + margin)) {
    DrawMarker(
        f.dl,
        ImVec2(static_cast<float>(xm.ToPixel(s.x[i])), static_cast<float>(ym.ToPixel(s.y[i]))), m,
        r, col, stroke);
  }
}

void DrawLine(const SeriesFrame& f, const Series& s) {
  const ImU32 col = s.color.ToImU32();
  const size_t n = std::min(s.x.size(), s.y.size());
  const float w = s.line_width * f.scale;
  for (const auto& piece : DecimateLine(s.x.data(), s.y.data(), n, f.L.xm, YMapOf(f.L, s))) {
    static_assert(sizeof(Vec2f) == sizeof(ImVec2), "Vec2f must match ImVec2");
    if (piece.size() == 1) {
      f.dl->AddCircleFilled(reinterpret_cast<const ImVec2*>(piece.data())[0], std::max(1.0f, w / 2),
                            col);
      continue;
    }
    // separate runs at sharp turns (ImGui's miter joins fold there), round joins between
    // thick runs
    const auto runs = SplitAtSharpTurns(piece);
    for (size_t r = 0; r < runs.size(); ++r) {
      const ImVec2* pts = reinterpret_cast<const ImVec2*>(runs[r].data());
      f.dl->AddPolyline(pts, static_cast<int>(runs[r].size()), col, 0, w);
      if (r > 0 && w > 1.5f) f.dl->AddCircleFilled(pts[0], w / 2, col, 8);
    }
  }
  if (s.marker != Marker::kNone) DrawMarkers(f, s, s.marker, s.marker_size * f.scale, 10);
}

void DrawScatter(const SeriesFrame& f, const Series& s) {
  const Marker m = s.marker == Marker::kNone ? Marker::kCircle : s.marker;
  const float r = s.marker_size * f.scale;
  // thousands of small markers: without the anti-aliasing fringe a filled marker is a
  // third of the triangles (llvmpipe's cost is per triangle); large ones keep it
  const ImDrawListFlags flags = f.dl->Flags;
  if (r < 4) f.dl->Flags &= ~ImDrawListFlags_AntiAliasedFill;
  // a circle under 4 px across covers the same few pixels as a square of its area, with 2
  // triangles instead of 6
  if (m == Marker::kCircle && r < 2) {
    DrawMarkers(f, s, Marker::kSquare, r * 0.886f, r);
  } else {
    DrawMarkers(f, s, m, r, r);
  }
  f.dl->Flags = flags;
}

// ---- boxes ----

void DrawBoxes(const SeriesFrame& f, const Series& s) {
  ImDrawList* dl = f.dl;
  const AxisMap& xm = f.L.xm;
  const float scale = f.scale;
  const ImU32 col = s.color.ToImU32();
  const float w = std::max(1.0f, s.line_width * scale);
  const ImU32 dark = Color{s.color.r * 0.5f, s.color.g * 0.5f, s.color.b * 0.5f, 1}.ToImU32();
  auto Y = [&](double v) { return static_cast<float>(YMapOf(f.L, s).ToPixel(v)); };
  for (size_t g = 0; g < std::min(s.x.size(), s.groups.size()); ++g) {
    const BoxStats b = ComputeBoxStats(s.groups[g]);
    if (b.count == 0) continue;
    const float xl = static_cast<float>(xm.ToPixel(s.x[g] - s.box_width / 2));
    const float xr = static_cast<float>(xm.ToPixel(s.x[g] + s.box_width / 2));
    const float xc = static_cast<float>(xm.ToPixel(s.x[g]));
    const float xq0 = static_cast<float>(xm.ToPixel(s.x[g] - s.box_width / 4));
    const float xq1 = static_cast<float>(xm.ToPixel(s.x[g] + s.box_width / 4));
    dl->AddRectFilled(ImVec2(xl, Y(b.q3)), ImVec2(xr, Y(b.q1)), WithAlpha(s.color, 0.35f));
    dl->AddRect(ImVec2(xl, Y(b.q3)), ImVec2(xr, Y(b.q1)), col, 0, 0, w);
    dl->AddLine(ImVec2(xc, Y(b.q3)), ImVec2(xc, Y(b.whisker_hi)), col, w);
    dl->AddLine(ImVec2(xc, Y(b.q1)), ImVec2(xc, Y(b.whisker_lo)), col, w);
    dl->AddLine(ImVec2(xq0, Y(b.whisker_hi)), ImVec2(xq1, Y(b.whisker_hi)), col, w);
    dl->AddLine(ImVec2(xq0, Y(b.whisker_lo)), ImVec2(xq1, Y(b.whisker_lo)), col, w);
    // the median: a 2-pixel-high bar centred on its pixel row (exact for tests)
    const float ym_px = std::floor(Y(b.median));
    dl->AddRectFilled(ImVec2(xl, ym_px - std::max(1.0f, std::round(scale)) + 1),
                      ImVec2(xr, ym_px + std::max(1.0f, std::round(scale))), dark);
    for (double o : b.outliers)
      dl->AddCircle(ImVec2(xc, Y(o)), 2.5f * scale, col, 10, 1.0f * scale);
  }
}

// ---- reference lines ----

// A horizontal (kHLine) or vertical (kVLine) line across the data area.
void DrawReferenceLine(const SeriesFrame& f, const Series& s) {
  const PlotLayout& L = f.L;
  ImVec2 a, b;
  if (s.kind == SeriesKind::kHLine) {
    const float y = static_cast<float>(YMapOf(L, s).ToPixel(s.value));
    a = ImVec2(L.plot_x0, y);
    b = ImVec2(L.plot_x1, y);
  } else {
    const float x = static_cast<float>(L.xm.ToPixel(s.value));
    a = ImVec2(x, L.plot_y0);
    b = ImVec2(x, L.plot_y1);
  }
  const ImU32 col = s.color.ToImU32();
  if (s.dashed) {
    DashedLine(f.dl, a, b, col, s.line_width * f.scale, 6 * f.scale);
  } else {
    f.dl->AddLine(a, b, col, s.line_width * f.scale);
  }
}

}  // namespace

// ---- DrawSeries ----

void DrawSeries(ImDrawList* dl, const PlotSpec& spec, const PlotState& st, const PlotLayout& L,
                float scale, ImGuiID id, PlotContext::Memory& memory) {
  const SeriesFrame f{dl, L, scale};
  for (size_t si = 0; si < spec.series.size(); ++si) {
    const Series& s = spec.series[si];
    if (!Visible(s, st)) continue;
    switch (s.kind) {
      case SeriesKind::kHeatmap:
        DrawHeatmap(f, s, id + static_cast<ImGuiID>(si) * 7919u, memory);
        break;
      case SeriesKind::kBand:
        DrawBand(f, s);
        break;
      case SeriesKind::kLine:
        DrawLine(f, s);
        break;
      case SeriesKind::kScatter:
        DrawScatter(f, s);
        break;
      case SeriesKind::kBoxes:
        DrawBoxes(f, s);
        break;
      case SeriesKind::kHLine:
      case SeriesKind::kVLine:
        DrawReferenceLine(f, s);
        break;
    }
  }
}

}  // namespace qscope::plot
