// What the remote display shows: callbacks run on the render thread, plus a query for work
// running in the background (rollouts, 2-D maps) that needs frames even when nobody touches the
// input. The server knows nothing else about the application.
#pragma once

#include <functional>

namespace qscope::serve {

// Handed to ServeApp::init on the render thread once the GL context and fonts exist.
struct ServeContext {
  void* title_font = nullptr;  // ImFont* of the frame driver's title font
  std::function<void()> wake;  // thread-safe: "a background result is ready, render frames"
};

struct ServeApp {
  // Optional: called once on the render thread before the first frame (create the app here:
  // it may need the GL context or the fonts).
  std::function<void(const ServeContext&)> init;
  // Called on the render thread between ImGui::NewFrame() and ImGui::Render(). Required.
  std::function<void()> draw;
  // True while results may still arrive and the picture may change without input; the server
  // then keeps rendering at up to ServeOptions::max_fps. Empty: never busy.
  std::function<bool()> busy;
  // Optional: called on the render thread after the last frame, while the GL context exists.
  std::function<void()> shutdown;
};

}  // namespace qscope::serve
