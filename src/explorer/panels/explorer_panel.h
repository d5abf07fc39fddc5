// The explorer's panels (one per file, panel_*.cpp): their base class, the factories
// ExplorerApp builds them with, and small widgets several of them use. Needs ImGui (render
// thread).
//
// Every panel draws from the one session its ExplorerApp owns; ExplorerApp::Draw has already
// run the session's frame (ExplorerSession::BeginFrame) when the panels draw, and each panel
// refreshes the session's views first (ExplorerSession::Update). A panel's own
// scene state is empty: the whole view is the session's state ("shared.explorer").
#pragma once

#include <imgui.h>

#include <memory>
#include <string>

#include "app/panel.h"
#include "explorer/explorer_session.h"
#include "plot/plot_data.h"

namespace qscope::explorer {

// What a panel draws from, this frame.
struct ExplorerFrame {
  ExplorerSession& session;  // views, map, player, jumps; hit_rects / plot_layouts to record
  ExplorerState& state;      // session.state(): what scenes store
  const RunData& run;        // session.run()
  float font_size;           // ImGui::GetFontSize(): widget widths are multiples of it
};

class ExplorerPanel : public app::Panel {
 public:
  explicit ExplorerPanel(ExplorerSession* session) : session_(*session) {}
  void Load(const JsonIn& in) final { in.RejectUnknown({}); }
  nlohmann::json Save() const final { return nlohmann::json::object(); }
  // Hands the frame to DrawPanel.
  void Draw(app::PanelContext& ctx) final;
  bool Busy() const final { return session_.Busy(); }
  // A control row and a plot of a few lines of text: 18 x 9 characters' heights.
  MinSize MinimumSize(float font_px) const override { return {18 * font_px, 9 * font_px}; }

 protected:
  // Draws the panel's contents into its window.
  virtual void DrawPanel(const ExplorerFrame& f) = 0;
  ExplorerSession& session_;
};

// ---- the panels ----
std::unique_ptr<ExplorerPanel> NewPerformancePanel(ExplorerSession* s);  // Fig. 1, iteration pick
std::unique_ptr<ExplorerPanel> NewRetrainPanel(ExplorerSession* s);      // Fig. 2
std::unique_ptr<ExplorerPanel> NewSlicePanel(ExplorerSession* s);        // Fig. 3/4, live
std::unique_ptr<ExplorerPanel> NewMagnifierPanel(ExplorerSession* s);    // nested magnifiers
std::unique_ptr<ExplorerPanel> NewPolicyPanel(ExplorerSession* s);       // policy, K, progress
std::unique_ptr<ExplorerPanel> NewCartPolePanel(ExplorerSession* s);     // the episode player
std::unique_ptr<ExplorerPanel> NewMapPanel(ExplorerSession* s);          // 2-D heat map
// Adds every explorer panel type ("explorer_slice", ...), each made with `session`.
void AddExplorerPanels(app::PanelTypes* types, ExplorerSession* session);

// ---- widgets ----

// Records the last ImGui item's rectangle as s.hit_rects[name]; `frame_width` > 0 cuts it to
// the widget's frame (without its label), e.g. a slider's track.
void RecordItem(ExplorerSession& s, const std::string& name, float frame_width = 0);

// Text on one line that fits the space left on it: shortened at a word boundary with "..."
// when too long (the whole text in a tooltip on hover), never cut mid-word.
void TextFitted(const std::string& text);
// Before the next item of `next_width` pixels: SameLine() when it fits on the current line,
// else nothing (it starts a new line). Rows of controls wrap instead of running off the panel.
void SameLineOrWrap(float next_width);
// Widths of the next item for SameLineOrWrap: a check box or radio button with `label`, a
// button, a widget of frame width `frame_width` with a label.
float CheckWidth(const char* label);
float ButtonWidth(const char* label);
float LabelledWidth(float frame_width, const char* label);

// The same for printf-style text.
void TextFittedF(const char* format, ...) IM_FMTARGS(1);

// A thin progress line: "label: 42% (refining)" / "label: done, 1000 points" / "from cache" /
// "label: failed: <why>".
void ProgressLine(const char* label, const SweepStatus& status);

// True on a click (press and release without dragging) of the last drawn plot area.
bool PlotClicked(bool hovered);

// The picked iteration as a dashed red line (the performance and retraining plots' live part).
plot::Series PickedIterationLine(int iteration);

// A one-line combo over the four state variables; returns true when changed.
bool StateVariableCombo(const char* label, StateVariable* v, float width);

}  // namespace qscope::explorer
