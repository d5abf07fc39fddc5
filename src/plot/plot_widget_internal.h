// Inside the plot widget (not for users of the library): the context's memory and the drawing
// stages shared by plot_widget.cpp (input, DrawPlot), plot_items.cpp (series) and
// plot_axes.cpp (axes, colour bar, legend). Needs ImGui.
#pragma once

#include <imgui.h>

#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "plot/plot_context.h"
#include "plot/plot_data.h"
#include "plot/plot_layout.h"
#include "plot/plot_state.h"

namespace qscope::plot {

// ---- the context's memory ----

enum class DragMode { kNone, kPan, kBoxZoom, kMoveMagnifier, kResizeMagnifier };

// The drag in progress of one plot (not saved in scenes).
struct Interaction {
  DragMode mode = DragMode::kNone;
  ImVec2 start_mouse;
  PlotLimits start_limits;
  Range start_y2;
  PlotLimits start_magnifier;
};

struct PlotContext::Memory {
  HeatmapTextureFactory heatmaps;                         // null: no heat-map textures
  float pixels_per_unit = 0;                              // 0: font_px / 16
  std::unordered_map<ImGuiID, Interaction> interactions;  // by the plot's ImGui id

  // The colormapped texture of a grid under `key`, updated only when the grid, its colour
  // range or its colormap changed; null without a texture factory.
  HeatmapTexture* HeatTexture(uint64_t key, const std::vector<float>& grid, int nx, int ny,
                              Range color_range, Colormap map, bool log_scale);

 private:
  struct CachedTexture {
    std::unique_ptr<HeatmapTexture> texture;
    uint64_t fingerprint = 0;
    int nx = 0;
  };
  std::unordered_map<uint64_t, CachedTexture> heat_;
};

// ---- primitives (plot_items.cpp) ----

// c with its alpha multiplied by a, packed for ImGui.
ImU32 WithAlpha(const Color& c, float a);
// A marker of radius r; crosses and pluses are stroked `stroke` pixels wide.
void DrawMarker(ImDrawList* dl, ImVec2 p, Marker m, float r, ImU32 col, float stroke = 1.5f);
// Text rotated 90 degrees counter-clockwise, centred on `center` (for the y label).
void AddVerticalText(ImDrawList* dl, ImVec2 center, ImU32 col, const char* text);
// Not hidden through the legend (unnamed series always show).
bool Visible(const Series& s, const PlotState& st);

// ---- series (plot_items.cpp) ----

// Draws every visible series of `spec` clipped to the data area; `scale` is the UI scale
// (line widths and marker sizes are at scale 1), `id` the plot's ImGui id (texture keys).
void DrawSeries(ImDrawList* dl, const PlotSpec& spec, const PlotState& st, const PlotLayout& L,
                float scale, ImGuiID id, PlotContext::Memory& memory);

// ---- axes, colour bar, legend (plot_axes.cpp) ----

// The legend of the layout (L.legend); `scale` as for DrawSeries.
void DrawLegend(ImDrawList* dl, const PlotSpec& spec, const PlotState& st, const PlotLayout& L,
                float scale);
// Where the title went, and whether it had to be shortened to fit the plot's width (the widget
// then shows it whole on hover).
struct TitleShown {
  bool shortened = false;
  ImVec2 min, max;  // its box (pixels)
};
// Frame, ticks, tick labels, axis labels (both y axes) and the title (in `title_font` when not
// null; shortened with "..." when wider than the plot).
TitleShown DrawAxes(ImDrawList* dl, const PlotSpec& spec, const PlotLayout& L, ImFont* title_font,
                    float scale);
// Frame, tick, grid and legend-box lines: 0.6 units, at least a pixel.
float AxisLineWidth(float scale);
void DrawColorbar(ImDrawList* dl, const PlotSpec& spec, const PlotLayout& L, ImGuiID id,
                  PlotContext::Memory& memory);

}  // namespace qscope::plot
