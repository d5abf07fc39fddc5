// The demo scene of `qscope serve --demo`: a button, a slider and a bar whose length follows the
// slider, laid out at fixed fractions of the image so that tests and the benchmark know where to
// click at any size (the widgets' centres do not depend on the UI scale):
//   button centre  (0.25 W, 0.30 H)        slider: x in [0.10 W, 0.90 W], centre line y = 0.50 H
//   bar            x in [0.10 W, 0.10 W + 0.80 W * value], y in [0.65 H, 0.75 H]
#pragma once

#include <atomic>

#include "serve/serve_app.h"

namespace qscope::serve {

// State of the demo, readable from any thread (tests check what a click did).
struct DemoState {
  std::atomic<int> clicks{0};       // button presses seen
  std::atomic<float> value{0.25f};  // slider value in [0, 1]
  std::atomic<int> text_chars{0};   // characters typed into the text field
  char text[64] = {};               // the text field (render thread only)
};

// Draw callback of the demo (a single undecorated window over the whole image).
void DrawDemo(DemoState& state);

// The demo as a ServeApp; `state` must outlive it.
ServeApp MakeDemoApp(DemoState& state);

}  // namespace qscope::serve
