// The off-screen frame driver: an OSMesa (llvmpipe) OpenGL 3.3 core context, Dear ImGui 1.86
// with its OpenGL3 backend, a fixed time step, queued input and captures to RGBA/PNG.
//
// Use from one thread (the render thread); only the InputQueue may be fed from other threads.
//
//   qscope::render::FrameDriver driver(1600, 1000);
//   driver.input().PushClick(100, 200);          // any thread
//   driver.Frame([&] { app.Draw(); });           // render thread: one ImGui frame
//   if (driver.Capture()) { /* pixels changed since the previous Capture */ }
//   const RgbaImage& img = driver.image();       // right way up, opaque
//
// Typical loop of an interactive host (VNC): while (running) { wait for input or
// driver.WantsFrame(); driver.Frame(draw); if (driver.Capture()) push driver.changed_rect(); }
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/image.h"
#include "render/input_queue.h"

namespace qscope::render {

// Raised for context, font or shader problems; the message says what and where.
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct FrameDriverOptions {
  int width = 1600;  // image size in pixels
  int height = 1000;
  double time_step = 1.0 / 60.0;  // seconds per frame fed to ImGui (fixed, reproducible)
  float base_font_px = 16.0f;     // font size at the reference size 1600x1000
  float min_font_px = 0;          // the font never gets smaller (kUiMinFontPx for a UI; 0: none)
  std::string font_path;          // empty: FindFont() (Debian DejaVu, then assets/)
  bool dark_style = false;        // ImGui dark colours; default light (paper-like)
  // Draw only where the draw data changed (DrawDamage); false: every frame whole (the
  // reference the partial frames are tested against).
  bool partial_redraw = true;
};

// Where a driver's time went, cumulative since it was made (milliseconds of wall time).
struct FrameTimings {
  long frames = 0;             // Frame() calls
  long frames_drawn = 0;       // of them, frames that drew (damage not empty)
  long long pixels_drawn = 0;  // the area of their damage rectangles
  double imgui_ms = 0;         // input, NewFrame, the app's draw, Render, the damage compare
  double gl_ms = 0;            // GL calls: clear and the backend's draw calls (llvmpipe queues)
  double finish_ms = 0;        // glFinish in Capture: llvmpipe rasterising, OSMesa's copy out
  double copy_ms = 0;          // Capture's copy of the drawn rectangle and its diff
};

// The smallest legible type of an interactive UI (the explorer in a browser, its screenshots):
// below it labels are cut rather than shrunk. Figures keep 0 (type scales freely).
constexpr float kUiMinFontPx = 14;

// UI scale for an image size: 1 at 1600x1000, proportional to the smaller relative side, so a
// 3200x2000 export has twice the font size (crisp, not blown up). Clamped to [0.5, 4].
float UiScaleForSize(int width, int height);

// The TrueType font: $QSCOPE_FONT, /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf, then
// assets/fonts/DejaVuSans.ttf (source tree, or next to the executable). Throws RenderError
// listing the places looked at when none exists.
std::string FindFont();

// A number identifying the GL context current on this thread (0: none). Every FrameDriver gets
// its own, never reused, so caches of GL objects (textures, programs) can be keyed by it and
// know when an object belongs to another or a destroyed context.
uint64_t CurrentContextId();

class FrameDriver {
 public:
  explicit FrameDriver(const FrameDriverOptions& options = {});
  // Default options at `width` x `height` pixels.
  FrameDriver(int width, int height);
  ~FrameDriver();
  FrameDriver(const FrameDriver&) = delete;
  FrameDriver& operator=(const FrameDriver&) = delete;

  // Thread-safe input for the next frames.
  InputQueue& input() { return input_; }

  // Runs one ImGui frame: applies one frame's worth of queued input (including resizes),
  // calls `draw` between ImGui::NewFrame() and ImGui::Render(), and renders into the
  // off-screen buffer. `draw` may call ImGui and any GL through the render helpers.
  void Frame(const std::function<void()>& draw);

  // Runs `frames` frames (new windows and tooltips appear only on their second frame; 3 is
  // enough for a still scene), then captures.
  void Settle(const std::function<void()>& draw, int frames = 3);

  // Reads the current frame into image(): top-down, alpha forced to 255. Returns true when the
  // pixels differ from the previous capture (always true the first time or after a resize);
  // changed_rect() then bounds the difference. Only what frames drew since the previous
  // capture is read (nothing at all when they drew nothing).
  bool Capture();
  const RgbaImage& image() const { return image_; }
  PixelRect changed_rect() const { return changed_rect_; }

  // Pipelining for a remote host: a frame whose damage covers the window under the pointer and
  // more draws that window first, finishes it, copies it into image() and calls
  // `ready(image(), changed)` with the bounds of what changed there, then submits the rest
  // (left to Capture()). The host can send the part the user is looking at while llvmpipe
  // rasterises the rest; the pixels come out the same as in one pass. Empty: one pass.
  void SetEarlyPart(std::function<void(const RgbaImage&, PixelRect changed)> ready);

  // Captures after Settle() and writes a PNG.
  void Screenshot(const std::function<void()>& draw, const std::string& png_path, int frames = 3);

  // True when a frame should be rendered: input is queued, a resize is pending, or frames are
  // owed after recent input (ImGui needs a few frames to settle hover/animations) or requested.
  bool WantsFrame() const;
  // Asks for `frames` more frames (e.g. a background result arrived). Thread-safe.
  void RequestFrames(int frames = 2);

  // Resizes the image (also reached through an InputEvent::Resize). Rebuilds the font when
  // the UI scale changes.
  void Resize(int width, int height);
  int width() const;
  int height() const;
  const FrameTimings& timings() const;
  float ui_scale() const;  // UiScaleForSize of the current size
  // The large font (1.3x) for plot titles at the current scale, as ImFont* (void* keeps imgui.h
  // out of this header); the regular font is ImGui's default.
  void* title_font() const;

  // Frames run so far and the simulated time (frames * time_step).
  long frame_count() const;
  double time() const;

 private:
  // glFinish, then copies `rects` of the frame into image_; returns the bounds of what differed.
  PixelRect FinishAndCopy(const std::vector<PixelRect>& rects);

  struct Impl;
  std::unique_ptr<Impl> impl_;
  InputQueue input_;
  RgbaImage image_;
  PixelRect changed_rect_;
};

}  // namespace qscope::render
