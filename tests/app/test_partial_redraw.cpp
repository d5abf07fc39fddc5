// Partial redraw (render/draw_damage.h): a frame drawn only where its draw data changed must
// come out pixel for pixel as the same frame drawn whole. Two drivers, one drawing partially
// and one whole, run the same scene through the same scripted input (hover readouts and their
// tooltips, a pan drag, wheel zoom, a legend click, leaving the window) frame by frame; every
// capture is compared exactly. And the partial one must actually have drawn less.
#include <catch2/catch.hpp>
#include <cstring>
#include <random>

#include "app/app.h"
#include "render/draw_damage.h"
#include "render/frame_driver.h"

using namespace qscope;
using render::PixelRect;

namespace {

bool Overlap(PixelRect a, PixelRect b) {
  return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}
bool Inside(PixelRect r, int x, int y) { return x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1; }

// A 2x2 grid of gallery panels with title bars: damage in one must not need the others.
const char* kScene = R"({"size": [900, 600], "panels": [
  {"type": "gallery", "id": "a", "title": "lines", "rect": [0, 0, 0.5, 0.5],
   "state": {"plot": "lines", "points": 400, "seed": 3}},
  {"type": "gallery", "id": "b", "title": "scatter", "rect": [0.5, 0, 0.5, 0.5],
   "state": {"plot": "scatter", "points": 400, "seed": 4}},
  {"type": "gallery", "id": "c", "title": "boxes", "rect": [0, 0.5, 0.5, 0.5],
   "state": {"plot": "boxes", "points": 400, "seed": 5}},
  {"type": "gallery", "id": "d", "title": "heatmap", "rect": [0.5, 0.5, 0.5, 0.5],
   "state": {"plot": "heatmap", "points": 400, "seed": 6}}]})";

struct Host {
  app::App app;
  render::FrameDriver driver;
  app::PanelContext ctx;
  explicit Host(bool partial)
      : driver([&] {
          render::FrameDriverOptions o;
          o.width = 900;
          o.height = 600;
          o.partial_redraw = partial;
          return o;
        }()) {
    app.LoadScene(nlohmann::json::parse(kScene), "partial redraw scene");
  }
  void Frame() {
    driver.Frame([&] { app.Draw(ctx); });
  }
};

}  // namespace

TEST_CASE("damage rectangles: merged ones cover the input and never overlap", "[app][damage]") {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> coord(0, 60);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<PixelRect> in;
    const int n = 1 + trial % 12;
    for (int i = 0; i < n; ++i) {
      const int x = coord(rng), y = coord(rng);
      in.push_back({x, y, x + 1 + coord(rng) / 3, y + 1 + coord(rng) / 3});
    }
    const std::vector<PixelRect> out = render::MergeRects(in, render::kMaxDamageRects);
    REQUIRE(out.size() <= render::kMaxDamageRects);
    for (size_t i = 0; i < out.size(); ++i)
      for (size_t j = i + 1; j < out.size(); ++j) REQUIRE_FALSE(Overlap(out[i], out[j]));
    for (const PixelRect& r : in) {
      for (int y = r.y0; y < r.y1; ++y) {
        for (int x = r.x0; x < r.x1; ++x) {
          bool covered = false;
          for (const PixelRect& o : out) covered = covered || Inside(o, x, y);
          REQUIRE(covered);
        }
      }
    }
  }
}

TEST_CASE("damage rectangles: an L of two windows costs its cells, not its bounding box",
          "[app][damage]") {
  // two panels that touch at a corner and overlap by a few pixels (window borders)
  const std::vector<PixelRect> in = {{0, 0, 400, 100}, {0, 96, 100, 400}};
  const std::vector<PixelRect> out = render::MergeRects(in, render::kMaxDamageRects);
  long long area = 0;
  for (const PixelRect& r : out) area += static_cast<long long>(r.x1 - r.x0) * (r.y1 - r.y0);
  CHECK(out.size() == 2);
  // the union is 400 x 100 + 100 x 300 pixels; its 16-pixel cells add at most a row and a column
  CHECK(area >= 400 * 100 + 100 * 300);
  CHECK(area <= 400 * 112 + 112 * 300);
  CHECK(area < 400 * 400 / 2);
}

TEST_CASE("partial redraw: every frame equals the frame drawn whole", "[app][damage]") {
  Host partial(true), whole(false);
  std::vector<render::InputEvent> script;
  auto move = [&](float x, float y) { script.push_back(render::InputEvent::MouseMove(x, y)); };
  auto button = [&](int b, bool down) {
    script.push_back(render::InputEvent::MouseButton(b, down));
  };
  // hover readouts (crosshair and tooltip) across panels, appearing and disappearing
  for (float x = 60; x < 880; x += 70) move(x, 150 + x / 10);
  move(200, 450);
  move(700, 450);
  // a pan drag in the lines plot, wheel zoom in the scatter plot
  move(220, 160);
  button(0, true);
  for (int i = 1; i <= 5; ++i) move(220.0f + 12 * i, 160.0f + 5 * i);
  button(0, false);
  move(650, 170);
  script.push_back(render::InputEvent::Wheel(0, 1));
  script.push_back(render::InputEvent::Wheel(0, -2));
  // a double-click fits the lines plot again
  move(240, 150);
  button(0, true);
  button(0, false);
  button(0, true);
  button(0, false);
  script.push_back(render::InputEvent::MouseLeave());

  int frames = 0, captures_changed = 0;
  auto step = [&] {
    partial.Frame();
    whole.Frame();
    const bool changed_p = partial.driver.Capture();
    const bool changed_w = whole.driver.Capture();
    ++frames;
    if (changed_w) ++captures_changed;
    CHECK(changed_p == changed_w);
    const render::RgbaImage& a = partial.driver.image();
    const render::RgbaImage& b = whole.driver.image();
    REQUIRE(a.pixels.size() == b.pixels.size());
    if (a.pixels != b.pixels) {
      const PixelRect d = render::ChangedRect(a, b);
      FAIL("frame " << frames << " differs from the whole frame in [" << d.x0 << ", " << d.x1
                    << ") x [" << d.y0 << ", " << d.y1 << ")");
    }
  };
  for (int i = 0; i < 3; ++i) step();
  for (const render::InputEvent& e : script) {
    partial.driver.input().Push(e);
    whole.driver.input().Push(e);
    for (int i = 0; i < 200 && !whole.driver.input().Empty(); ++i) step();
    step();  // the frame after: tooltips settle
  }
  for (int i = 0; i < 3; ++i) step();
  CHECK(captures_changed > 10);  // the script did change the picture
  const render::FrameTimings& tp = partial.driver.timings();
  const render::FrameTimings& tw = whole.driver.timings();
  INFO("partial: " << tp.frames_drawn << " of " << tp.frames << " frames drawn, " << tp.pixels_drawn
                   << " pixels; whole: " << tw.pixels_drawn);
  CHECK(tw.frames_drawn == tw.frames);
  CHECK(tp.frames_drawn < tp.frames);            // unchanged frames draw nothing
  CHECK(tp.pixels_drawn < tw.pixels_drawn / 3);  // and changed ones only what changed
}
