// The plot widget, DrawPlot in named stages: the frame (size, limits, layout), the input (legend
// clicks, fit, drags, wheel zoom), the data area (grid, series, magnifier, crosshair) and the
// frame around it (plot_axes.cpp), then the hover tooltip. Series: plot_items.cpp.
//
// Sections: the frame | input | the data area | DrawPlot
#include "plot/plot_widget.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "plot/plot_widget_internal.h"

namespace qscope::plot {
namespace {

// ---- the frame ----

// What one DrawPlot call knows about its place on screen and the mouse.
struct PlotFrame {
  ImGuiID id = 0;  // "##plot" inside the plot's ID scope: input and texture keys
  ImVec2 pos, size;
  float font_px = 16, scale = 1;  // scale: 1 at 16 px
  MeasureText measure;
  ImFont* title_font = nullptr;  // the second font when loaded (FrameDriver's 1.3x font)
  PlotLayout layout;
  ImVec2 mouse;
  bool hovered = false, active = false, window_hovered = false;
  LegendLayout legend;  // from the layout before this frame's view change
};

PlotContext::Memory& CurrentMemory() {
  PlotContext* context = GetCurrentPlotContext();
  if (!context) {
    throw std::logic_error(
        "plot::DrawPlot: no current PlotContext (make one current with plot::ScopedPlotContext)");
  }
  return context->memory();
}

PlotLayout Layout(const PlotSpec& spec, const PlotState& st, const PlotFrame& f) {
  return ComputePlotLayout(spec, st, f.pos.x, f.pos.y, f.pos.x + f.size.x, f.pos.y + f.size.y,
                           f.font_px, f.measure);
}

// Sizes and fonts, the limits (fitted when auto_fit) and the layout.
PlotFrame BeginFrame(const PlotSpec& spec, PlotState* st, ImVec2 size) {
  PlotFrame f;
  f.id = ImGui::GetID("##plot");
  f.pos = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  if (size.x <= 0) size.x = std::max(avail.x, 50.0f);
  if (size.y <= 0) size.y = std::max(avail.y, 50.0f);
  f.size = size;
  f.font_px = ImGui::GetFontSize();
  const float per_unit = GetCurrentPlotContext()->pixels_per_unit();
  f.scale = per_unit > 0 ? per_unit : f.font_px / 16.0f;
  f.measure = [](const std::string& s) { return ImGui::CalcTextSize(s.c_str()).x; };
  const ImGuiIO& io = ImGui::GetIO();
  f.title_font = io.Fonts->Fonts.Size > 1 ? io.Fonts->Fonts[1] : nullptr;
  if (st->auto_fit) DataRanges(spec, st->hidden, &st->limits.x, &st->limits.y, &st->y2_limits);
  if (!st->limits.x.Valid()) st->limits.x = {0, 1};
  if (!st->limits.y.Valid()) st->limits.y = {0, 1};
  if (!st->y2_limits.Valid()) st->y2_limits = {0, 1};
  f.layout = Layout(spec, *st, f);
  return f;
}

// The invisible button over the data area that takes the mouse, and what the mouse is over.
void PlaceInputButton(PlotFrame* f) {
  const PlotLayout& L = f->layout;
  ImGui::SetCursorScreenPos(ImVec2(L.plot_x0, L.plot_y0));
  ImGui::InvisibleButton(
      "##plot",
      ImVec2(std::max(1.0f, L.plot_x1 - L.plot_x0), std::max(1.0f, L.plot_y1 - L.plot_y0)),
      ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
  f->hovered = ImGui::IsItemHovered();
  f->active = ImGui::IsItemActive();
  f->mouse = ImGui::GetIO().MousePos;
  f->legend = L.legend;
  f->window_hovered = ImGui::IsWindowHovered();
}

// ---- input ----

bool MouseIn(const PlotFrame& f, ImVec2 a, ImVec2 b) {
  return f.mouse.x >= a.x && f.mouse.x < b.x && f.mouse.y >= a.y && f.mouse.y < b.y;
}

// The magnifier rectangle in pixels: top-left a, bottom-right b.
void MagnifierPixels(const PlotLayout& L, const PlotLimits& m, ImVec2* a, ImVec2* b) {
  *a = ImVec2(static_cast<float>(L.xm.ToPixel(m.x.lo)), static_cast<float>(L.ym.ToPixel(m.y.hi)));
  *b = ImVec2(static_cast<float>(L.xm.ToPixel(m.x.hi)), static_cast<float>(L.ym.ToPixel(m.y.lo)));
}

// A magnifier without a rectangle yet gets the middle of the view.
void DefaultMagnifierRect(PlotState* st) {
  if (!st->magnifier || st->magnifier_rect.x.Valid()) return;
  const double cx = (st->limits.x.lo + st->limits.x.hi) / 2,
               wx = (st->limits.x.hi - st->limits.x.lo) / 20;
  const double cy = (st->limits.y.lo + st->limits.y.hi) / 2,
               wy = (st->limits.y.hi - st->limits.y.lo) / 10;
  st->magnifier_rect = {{cx - wx, cx + wx}, {cy - wy, cy + wy}};
}

// A click on a legend row hides or shows its series; true when one was hit.
bool HandleLegendClick(const PlotSpec& spec, const PlotFrame& f, PlotState* st, PlotResult* res) {
  if (!f.hovered || !ImGui::IsMouseClicked(0)) return false;
  bool hit = false;
  if (!f.legend.shown) return false;
  for (const LegendLayout::Row& r : f.legend.rows) {
    if (!MouseIn(f, ImVec2(r.x0, r.y0), ImVec2(r.x1, r.y1))) continue;
    const std::string& name = spec.series[r.series].name;
    if (st->hidden.count(name)) {
      st->hidden.erase(name);
    } else {
      st->hidden.insert(name);
    }
    hit = true;
    res->view_changed = true;
  }
  return hit;
}

// Double-click: fit to the data. A press: starts a pan, a box zoom (right button) or a drag
// of the magnifier rectangle (inside it) or of its resize grip (its lower-right corner).
void HandleClicks(const PlotSpec& spec, const PlotFrame& f, bool legend_click, PlotState* st,
                  Interaction* in, PlotResult* res) {
  if (f.hovered && ImGui::IsMouseDoubleClicked(0) && !legend_click) {
    st->auto_fit = true;
    DataRanges(spec, st->hidden, &st->limits.x, &st->limits.y, &st->y2_limits);
    res->view_changed = true;
    in->mode = DragMode::kNone;
    return;
  }
  if (!f.active || in->mode != DragMode::kNone || legend_click ||
      !(ImGui::IsMouseClicked(0) || ImGui::IsMouseClicked(1))) {
    return;
  }
  in->start_mouse = f.mouse;
  in->start_limits = st->limits;
  in->start_y2 = st->y2_limits;
  in->start_magnifier = st->magnifier_rect;
  if (ImGui::IsMouseClicked(1)) {
    in->mode = DragMode::kBoxZoom;
    return;
  }
  in->mode = DragMode::kPan;
  if (!st->magnifier) return;
  ImVec2 a, b;
  MagnifierPixels(f.layout, st->magnifier_rect, &a, &b);
  const float grip = 0.6f * f.font_px;
  if (std::fabs(f.mouse.x - b.x) < grip && std::fabs(f.mouse.y - b.y) < grip) {
    in->mode = DragMode::kResizeMagnifier;
  } else if (MouseIn(f, a, b)) {
    in->mode = DragMode::kMoveMagnifier;
  }
}

// Pixel spans of the data area: width, and height negative (y grows down).
double SpanX(const PlotLayout& L) { return L.plot_x1 - L.plot_x0; }
double SpanY(const PlotLayout& L) { return L.plot_y0 - L.plot_y1; }

void ContinuePan(const PlotSpec& spec, const PlotFrame& f, ImVec2 d, PlotState* st,
                 const Interaction& in, PlotResult* res) {
  if (d.x == 0 && d.y == 0) return;
  const PlotLimits before = st->limits;
  st->limits.x = PanRange(in.start_limits.x, d.x, SpanX(f.layout), spec.x.scale);
  st->limits.y = PanRange(in.start_limits.y, d.y, SpanY(f.layout), spec.y.scale);
  st->y2_limits = PanRange(in.start_y2, d.y, SpanY(f.layout), spec.y2.scale);
  if (!(before == st->limits)) {
    st->auto_fit = false;
    res->view_changed = true;
  }
}

void ContinueMagnifierDrag(const PlotSpec& spec, const PlotFrame& f, ImVec2 d, PlotState* st,
                           const Interaction& in, PlotResult* res) {
  const PlotLayout& L = f.layout;
  PlotLimits m = in.start_magnifier;
  if (in.mode == DragMode::kMoveMagnifier) {
    // shift by the dragged distance in the view's units (transformed space for log)
    auto shift = [](Range r, Range view, double delta_px, double span_px, AxisScale sc) {
      const Range moved = PanRange(view, -delta_px, span_px, sc);
      const double t = AxisForward(moved.lo, sc) - AxisForward(view.lo, sc);
      return Range{AxisInverse(AxisForward(r.lo, sc) + t, sc),
                   AxisInverse(AxisForward(r.hi, sc) + t, sc)};
    };
    m.x = shift(m.x, in.start_limits.x, d.x, SpanX(L), spec.x.scale);
    m.y = shift(m.y, in.start_limits.y, d.y, SpanY(L), spec.y.scale);
  } else {
    const AxisMap xm0{in.start_limits.x, spec.x.scale, L.plot_x0, L.plot_x1};
    const AxisMap ym0{in.start_limits.y, spec.y.scale, L.plot_y1, L.plot_y0};
    const double nx = xm0.FromPixel(xm0.ToPixel(m.x.hi) + d.x);
    const double ny = ym0.FromPixel(ym0.ToPixel(m.y.lo) + d.y);
    if (nx > m.x.lo) m.x.hi = nx;
    if (ny < m.y.hi) m.y.lo = ny;
  }
  if (!(m == st->magnifier_rect)) {
    st->magnifier_rect = m;
    res->magnifier_changed = true;
  }
}

// The drag in progress: pan and magnifier drags follow the mouse while the left button is
// down; a box zoom applies on the right button's release.
void ContinueDrag(const PlotSpec& spec, const PlotFrame& f, PlotState* st, Interaction* in,
                  PlotResult* res) {
  const ImVec2 d(f.mouse.x - in->start_mouse.x, f.mouse.y - in->start_mouse.y);
  switch (in->mode) {
    case DragMode::kPan:
      if (ImGui::IsMouseDown(0)) {
        ContinuePan(spec, f, d, st, *in, res);
      } else {
        in->mode = DragMode::kNone;
      }
      break;
    case DragMode::kMoveMagnifier:
    case DragMode::kResizeMagnifier:
      if (ImGui::IsMouseDown(0)) {
        ContinueMagnifierDrag(spec, f, d, st, *in, res);
      } else {
        in->mode = DragMode::kNone;
      }
      break;
    case DragMode::kBoxZoom:
      if (!ImGui::IsMouseDown(1)) {
        in->mode = DragMode::kNone;
        const bool zx = std::fabs(d.x) > 3, zy = std::fabs(d.y) > 3;
        if (zx) st->limits.x = RangeFromPixels(f.layout.xm, in->start_mouse.x, f.mouse.x);
        if (zy) st->limits.y = RangeFromPixels(f.layout.ym, in->start_mouse.y, f.mouse.y);
        if (zy && f.layout.has_y2)
          st->y2_limits = RangeFromPixels(f.layout.ym2, in->start_mouse.y, f.mouse.y);
        if (zx || zy) {
          st->auto_fit = false;
          res->view_changed = true;
        }
      }
      break;
    case DragMode::kNone:
      break;
  }
}

// The wheel zooms about the mouse: over the data area both axes, over an axis that one.
void HandleWheel(const PlotSpec& spec, const PlotFrame& f, PlotState* st, PlotResult* res) {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.MouseWheel == 0 || !f.window_hovered) return;
  const PlotLayout& L = f.layout;
  const double factor = WheelZoomFactor(io.MouseWheel);
  const bool over_x = MouseIn(f, ImVec2(L.plot_x0, L.plot_y1), ImVec2(L.plot_x1, L.y1));
  const bool over_y = MouseIn(f, ImVec2(L.x0, L.plot_y0), ImVec2(L.plot_x0, L.plot_y1));
  const bool over_y2 =
      L.has_y2 && MouseIn(f, ImVec2(L.plot_x1, L.plot_y0), ImVec2(L.x1, L.plot_y1));
  if (f.hovered || over_x)
    st->limits.x = ZoomRange(st->limits.x, L.xm.FromPixel(f.mouse.x), factor, spec.x.scale);
  if (f.hovered || over_y)
    st->limits.y = ZoomRange(st->limits.y, L.ym.FromPixel(f.mouse.y), factor, spec.y.scale);
  if ((f.hovered || over_y2) && L.has_y2)
    st->y2_limits = ZoomRange(st->y2_limits, L.ym2.FromPixel(f.mouse.y), factor, spec.y2.scale);
  if (f.hovered || over_x || over_y || over_y2) {
    st->auto_fit = false;
    res->view_changed = true;
  }
}

// ---- the data area ----

void DrawGrid(ImDrawList* dl, const PlotLayout& L, float scale) {
  const ImU32 grid = IM_COL32(232, 232, 232, 255);
  const float thin = AxisLineWidth(scale);
  for (const Tick& t : L.xticks) {
    const float x = std::floor(static_cast<float>(L.xm.ToPixel(t.value))) + 0.5f;
    dl->AddLine(ImVec2(x, L.plot_y0), ImVec2(x, L.plot_y1), grid, thin);
  }
  for (const Tick& t : L.yticks) {
    const float y = std::floor(static_cast<float>(L.ym.ToPixel(t.value))) + 0.5f;
    dl->AddLine(ImVec2(L.plot_x0, y), ImVec2(L.plot_x1, y), grid, thin);
  }
}

// The magnifier rectangle with its resize grip, and the box being zoomed.
void DrawOverlays(ImDrawList* dl, const PlotFrame& f, const PlotState& st, const Interaction& in) {
  if (st.magnifier) {
    ImVec2 a, b;
    MagnifierPixels(f.layout, st.magnifier_rect, &a, &b);
    dl->AddRectFilled(a, b, IM_COL32(255, 200, 0, 40));
    dl->AddRect(a, b, IM_COL32(230, 120, 0, 255), 0, 0, 1.5f * f.scale);
    dl->AddRectFilled(ImVec2(b.x - 0.35f * f.font_px, b.y - 0.35f * f.font_px), b,
                      IM_COL32(230, 120, 0, 255));
  }
  if (in.mode == DragMode::kBoxZoom) {
    dl->AddRectFilled(in.start_mouse, f.mouse, IM_COL32(60, 120, 220, 50));
    dl->AddRect(in.start_mouse, f.mouse, IM_COL32(60, 120, 220, 200));
  }
}

// The crosshair, and what the tooltip reads out (the nearest point within 2 font sizes).
void DrawCrosshair(ImDrawList* dl, const PlotSpec& spec, const PlotFrame& f, const PlotState& st,
                   PlotResult* res) {
  const PlotLayout& L = f.layout;
  const ImU32 hair = IM_COL32(120, 120, 120, 160);
  dl->AddLine(ImVec2(f.mouse.x, L.plot_y0), ImVec2(f.mouse.x, L.plot_y1), hair);
  dl->AddLine(ImVec2(L.plot_x0, f.mouse.y), ImVec2(L.plot_x1, f.mouse.y), hair);
  res->hover = ComputeHoverReadout(spec, st.hidden, L, f.mouse.x, f.mouse.y, 2.0 * f.font_px);
  if (res->hover.found) {
    res->hover_series = res->hover.series;
    res->hover_index = res->hover.index;
  }
}

// White background, grid, series, overlays and the crosshair, clipped to the data area.
void DrawDataArea(ImDrawList* dl, const PlotSpec& spec, const PlotFrame& f, const PlotState& st,
                  const Interaction& in, PlotContext::Memory& memory, PlotResult* res) {
  const PlotLayout& L = f.layout;
  dl->AddRectFilled(ImVec2(L.plot_x0, L.plot_y0), ImVec2(L.plot_x1, L.plot_y1),
                    IM_COL32(255, 255, 255, 255));
  dl->PushClipRect(ImVec2(L.plot_x0, L.plot_y0), ImVec2(L.plot_x1, L.plot_y1), true);
  DrawGrid(dl, L, f.scale);
  DrawSeries(dl, spec, st, L, f.scale, f.id, memory);
  DrawOverlays(dl, f, st, in);
  if (f.hovered && st.crosshair && in.mode == DragMode::kNone) DrawCrosshair(dl, spec, f, st, res);
  dl->PopClipRect();
}

std::string FormatValue(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

// The readout: the x quantity and every series' value there (the points ringed), else the
// mouse position in data units.
void DrawHoverTooltip(ImDrawList* dl, const PlotSpec& spec, const PlotFrame& f,
                      const PlotResult& res) {
  const PlotLayout& L = f.layout;
  const HoverReadout& h = res.hover;
  ImGui::BeginTooltip();
  if (!h.found) {
    std::string text = QuantityName(spec.x, "x") + " = " + FormatValue(L.xm.FromPixel(f.mouse.x)) +
                       "   " + QuantityName(spec.y, "y") + " = " +
                       FormatValue(L.ym.FromPixel(f.mouse.y));
    if (L.has_y2)
      text += "   " + QuantityName(spec.y2, "y2") + " = " + FormatValue(L.ym2.FromPixel(f.mouse.y));
    ImGui::TextUnformatted(text.c_str());
  } else {
    ImGui::Text("%s = %s", h.x_name.c_str(), FormatValue(h.x).c_str());
    for (const HoverReadout::Entry& e : h.entries) {
      const Series& s = spec.series[e.series];
      const ImVec2 p(static_cast<float>(L.xm.ToPixel(s.x[e.index])),
                     static_cast<float>(YMapOf(L, s).ToPixel(e.y)));
      dl->AddCircle(p, 4.0f * f.scale, IM_COL32(0, 0, 0, 255), 12, 1.5f * f.scale);
      ImGui::ColorButton("##c", ImColor(s.color.ToImU32()),
                         ImGuiColorEditFlags_NoTooltip | ImGuiColorEditFlags_NoBorder,
                         ImVec2(0.7f * f.font_px, 0.7f * f.font_px));
      ImGui::SameLine();
      ImGui::Text("%s: %s", e.name.c_str(), FormatValue(e.y).c_str());
    }
  }
  ImGui::EndTooltip();
}

// Key L over the plot shows or hides the legend (PlotState::legend).
void HandleLegendKey(const PlotFrame& f, PlotState* st, PlotResult* res) {
  if (!f.hovered) return;
  const ImGuiIO& io = ImGui::GetIO();
  for (int i = 0; i < io.InputQueueCharacters.Size; ++i) {
    const ImWchar c = io.InputQueueCharacters[i];
    if (c == 'l' || c == 'L') {
      st->legend = !st->legend;
      res->view_changed = true;
    }
  }
}

}  // namespace

// ---- DrawPlot ----

PlotResult DrawPlot(const char* id, const PlotSpec& spec, PlotState* st, ImVec2 size) {
  PlotContext::Memory& memory = CurrentMemory();
  PlotResult res;
  ImGui::PushID(id);
  PlotFrame f = BeginFrame(spec, st, size);

  PlaceInputButton(&f);
  res.hovered = f.hovered;
  Interaction& in = memory.interactions[f.id];
  DefaultMagnifierRect(st);
  const bool legend_click = HandleLegendClick(spec, f, st, &res);
  HandleClicks(spec, f, legend_click, st, &in, &res);
  ContinueDrag(spec, f, st, &in, &res);
  HandleWheel(spec, f, st, &res);
  HandleLegendKey(f, st, &res);
  if (res.view_changed) f.layout = Layout(spec, *st, f);

  ImDrawList* dl = ImGui::GetWindowDrawList();
  DrawDataArea(dl, spec, f, *st, in, memory, &res);
  const TitleShown title = DrawAxes(dl, spec, f.layout, f.title_font, f.scale);
  DrawColorbar(dl, spec, f.layout, f.id, memory);
  DrawLegend(dl, spec, *st, f.layout, f.scale);
  if (f.hovered && st->crosshair && in.mode == DragMode::kNone) {
    DrawHoverTooltip(dl, spec, f, res);
  } else if (title.shortened && in.mode == DragMode::kNone && ImGui::IsWindowHovered() &&
             ImGui::IsMouseHoveringRect(title.min, title.max)) {
    ImGui::SetTooltip("%s", spec.title.c_str());  // the whole title
  }
  ImGui::SetCursorScreenPos(f.pos);
  ImGui::Dummy(f.size);
  ImGui::PopID();
  res.layout = f.layout;
  res.layout.title_x0 = title.min.x;
  res.layout.title_y0 = title.min.y;
  res.layout.title_x1 = title.max.x;
  res.layout.title_y1 = title.max.y;
  res.layout.title_shortened = title.shortened;
  return res;
}

}  // namespace qscope::plot
