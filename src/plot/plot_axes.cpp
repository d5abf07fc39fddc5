// The plot widget's frame around the data: axes (frame, ticks, labels, title), the colour bar
// of the first heat map and the legend.
//
// Sections: legend | axes | colour bar
#include <algorithm>
#include <cfloat>
#include <cmath>

#include "plot/plot_widget_internal.h"

namespace qscope::plot {

// ---- legend ----

float AxisLineWidth(float scale) { return std::max(1.0f, std::round(0.6f * scale)); }

void DrawLegend(ImDrawList* dl, const PlotSpec& spec, const PlotState& st, const PlotLayout& L,
                float scale) {
  const LegendLayout& lg = L.legend;
  if (!lg.shown) return;
  const float fs = L.font_px;
  dl->AddRectFilled(ImVec2(lg.x0, lg.y0), ImVec2(lg.x1, lg.y1), IM_COL32(255, 255, 255, 230), 0);
  dl->AddRect(ImVec2(lg.x0, lg.y0), ImVec2(lg.x1, lg.y1), IM_COL32(160, 160, 160, 255), 0, 0,
              AxisLineWidth(scale));
  for (const LegendLayout::Row& r : lg.rows) {
    const Series& s = spec.series[r.series];
    const bool vis = Visible(s, st);
    const ImU32 col = vis ? s.color.ToImU32() : IM_COL32(190, 190, 190, 255);
    const float cy = (r.y0 + r.y1) / 2;
    const float sx0 = r.x0 + lg.pad, sx1 = sx0 + lg.swatch_w;
    const ImVec2 mid((sx0 + sx1) / 2, cy);
    switch (s.kind) {
      case SeriesKind::kScatter:
        DrawMarker(dl, mid, s.marker == Marker::kNone ? Marker::kCircle : s.marker,
                   s.marker_size * scale, col, s.line_width * scale);
        break;
      case SeriesKind::kBand:
      case SeriesKind::kBoxes:
      case SeriesKind::kHeatmap:
        dl->AddRectFilled(ImVec2(sx0, cy - 0.3f * fs), ImVec2(sx1, cy + 0.3f * fs),
                          vis ? WithAlpha(s.color, 0.4f) : col);
        break;
      default:
        dl->AddLine(ImVec2(sx0, cy), ImVec2(sx1, cy), col, std::max(1.0f, s.line_width * scale));
        if (s.marker != Marker::kNone)
          DrawMarker(dl, mid, s.marker, s.marker_size * scale, col, s.line_width * scale);
        break;
    }
    dl->AddText(ImVec2(sx1 + lg.pad, std::round(cy - fs / 2)),
                vis ? IM_COL32(20, 20, 20, 255) : IM_COL32(160, 160, 160, 255), s.name.c_str());
  }
}

// ---- axes ----

TitleShown DrawAxes(ImDrawList* dl, const PlotSpec& spec, const PlotLayout& L, ImFont* title_font,
                    float scale) {
  TitleShown shown;
  const ImU32 ink = IM_COL32(30, 30, 30, 255);
  const float fs = L.font_px;
  const float thin = AxisLineWidth(scale);
  dl->AddRect(ImVec2(L.plot_x0, L.plot_y0), ImVec2(L.plot_x1 + 1, L.plot_y1 + 1), ink, 0, 0, thin);
  for (const Tick& t : L.xticks) {
    const float x = std::floor(static_cast<float>(L.xm.ToPixel(t.value))) + 0.5f;
    dl->AddLine(ImVec2(x, L.plot_y1 + 1), ImVec2(x, L.plot_y1 + 1 + L.tick_len), ink, thin);
    const ImVec2 sz = ImGui::CalcTextSize(t.label.c_str());
    dl->AddText(ImVec2(std::round(x - sz.x / 2), L.plot_y1 + L.tick_len + L.label_gap), ink,
                t.label.c_str());
  }
  for (const Tick& t : L.yticks) {
    const float y = std::floor(static_cast<float>(L.ym.ToPixel(t.value))) + 0.5f;
    dl->AddLine(ImVec2(L.plot_x0 - L.tick_len, y), ImVec2(L.plot_x0, y), ink, thin);
    const ImVec2 sz = ImGui::CalcTextSize(t.label.c_str());
    dl->AddText(ImVec2(L.plot_x0 - L.tick_len - L.label_gap - sz.x, std::round(y - sz.y / 2)), ink,
                t.label.c_str());
  }
  if (!spec.x.label.empty()) {
    const ImVec2 sz = ImGui::CalcTextSize(spec.x.label.c_str());
    dl->AddText(
        ImVec2(std::round((L.plot_x0 + L.plot_x1 - sz.x) / 2), L.y1 - std::round(0.5f * fs) - sz.y),
        ink, spec.x.label.c_str());
  }
  if (!L.y_label.empty()) {
    AddVerticalText(dl, ImVec2(L.x0 + std::round(0.5f * fs) + fs / 2, L.y_label_cy), ink,
                    L.y_label.c_str());
  }
  if (L.has_y2) {
    for (const Tick& t : L.y2ticks) {
      const float y = std::floor(static_cast<float>(L.ym2.ToPixel(t.value))) + 0.5f;
      dl->AddLine(ImVec2(L.plot_x1 + 1, y), ImVec2(L.plot_x1 + 1 + L.tick_len, y), ink, thin);
      const ImVec2 sz = ImGui::CalcTextSize(t.label.c_str());
      dl->AddText(ImVec2(L.plot_x1 + L.tick_len + L.label_gap + 1, std::round(y - sz.y / 2)), ink,
                  t.label.c_str());
    }
    if (!spec.y2.label.empty()) {
      AddVerticalText(dl, ImVec2(L.y2label_x, (L.plot_y0 + L.plot_y1) / 2), ink,
                      spec.y2.label.c_str());
    }
  }
  if (!spec.title.empty()) {
    ImFont* f = title_font ? title_font : ImGui::GetFont();
    const float tfs = std::round(1.3f * fs);
    const auto width = [&](const std::string& t) {
      return f->CalcTextSizeA(tfs, FLT_MAX, 0, t.c_str()).x;
    };
    // centred on the data area, inside the whole plot's width
    const float pad = std::round(0.5f * fs);
    const std::string title = EllipsizeText(spec.title, L.x1 - L.x0 - 2 * pad, width);
    shown.shortened = title != spec.title;
    const ImVec2 sz = f->CalcTextSizeA(tfs, FLT_MAX, 0, title.c_str());
    const float x = std::clamp(std::round((L.plot_x0 + L.plot_x1 - sz.x) / 2), L.x0 + pad,
                               std::max(L.x0 + pad, L.x1 - pad - sz.x));
    shown.min = ImVec2(x, L.y0 + std::round(0.5f * fs));
    shown.max = ImVec2(x + sz.x, shown.min.y + sz.y);
    dl->AddText(f, tfs, shown.min, ink, title.c_str());
  }
  return shown;
}

// ---- colour bar ----

void DrawColorbar(ImDrawList* dl, const PlotSpec& spec, const PlotLayout& L, ImGuiID id,
                  PlotContext::Memory& memory) {
  if (!L.has_colorbar) return;
  const Series& h = spec.series[L.colorbar_series];
  const Range cr = L.colorbar_map.range;
  // the bar goes through the same colormap pass: 256 values from lo to hi
  std::vector<float> ramp(256);
  for (int i = 0; i < 256; ++i) {
    const double t = i / 255.0;
    ramp[i] = static_cast<float>(AxisInverse(
        AxisForward(cr.lo, L.colorbar_map.scale) + t * (AxisForward(cr.hi, L.colorbar_map.scale) -
                                                        AxisForward(cr.lo, L.colorbar_map.scale)),
        L.colorbar_map.scale));
  }
  if (HeatmapTexture* tex =
          memory.HeatTexture(id ^ 0x9e3779b9u, ramp, 1, 256, cr, h.colormap, h.color_log)) {
    dl->AddImage(tex->texture_id(), ImVec2(L.colorbar_x0, L.plot_y0),
                 ImVec2(L.colorbar_x1, L.plot_y1), ImVec2(0, 1), ImVec2(1, 0));
  }
  const ImU32 ink = IM_COL32(30, 30, 30, 255);
  dl->AddRect(ImVec2(L.colorbar_x0, L.plot_y0), ImVec2(L.colorbar_x1 + 1, L.plot_y1 + 1), ink);
  float widest = 0;
  for (const Tick& t : L.colorbar_ticks) {
    const float y = std::floor(static_cast<float>(L.colorbar_map.ToPixel(t.value))) + 0.5f;
    dl->AddLine(ImVec2(L.colorbar_x1, y), ImVec2(L.colorbar_x1 + L.tick_len, y), ink);
    const ImVec2 sz = ImGui::CalcTextSize(t.label.c_str());
    widest = std::max(widest, sz.x);
    dl->AddText(ImVec2(L.colorbar_x1 + L.tick_len + L.label_gap, std::round(y - sz.y / 2)), ink,
                t.label.c_str());
  }
  if (!spec.colorbar_label.empty()) {
    AddVerticalText(
        dl,
        ImVec2(L.colorbar_x1 + L.tick_len + L.label_gap + widest + 0.5f * L.font_px + L.font_px / 2,
               (L.plot_y0 + L.plot_y1) / 2),
        ink, spec.colorbar_label.c_str());
  }
}

}  // namespace qscope::plot
