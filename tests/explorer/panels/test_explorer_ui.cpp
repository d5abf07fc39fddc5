// The explorer rendered off-screen and driven by scripted input through the InputQueue (the
// remote display's path): clicks, drags and keys change the explorer state as expected; a
// scene saved after an interaction loads to the same state and the same draw; every panel
// renders (with magnifiers, map, epsilon-greedy, player) without ImGui asserting.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "explorer/explorer_model.h"
#include "explorer/explorer_session.h"
#include "explorer/explorer_state.h"
#include "explorer/panels/explorer_app.h"
#include "render/frame_driver.h"
#include "render/input_queue.h"
#include "store/atomic_file.h"
#include "support/run_command.h"
#include "support/temp_dir.h"

using namespace qscope;
using namespace qscope::explorer;
using namespace qscope::plot;

namespace {

struct Explorer {
  render::FrameDriver driver{1600, 1000};
  ExplorerApp app{ExplorerOptions{.run_dir = "default", .num_threads = 2}};

  Explorer() {
    REQUIRE(app.session().run().num_iterations() > 0);  // the bundled run
    // keep the computations small: these tests check the UI, not the numbers
    app.state().slice.points = 600;
    app.state().horizon = 200;
    app.state().magnifier_points = 300;
    Settle();
  }
  void Run(int frames) {
    for (int i = 0; i < frames; ++i) driver.Frame([&] { app.Draw(); });
  }
  // frames until the queued input is consumed and the background work is done
  void Settle() {
    for (int i = 0; i < 200 && !driver.input().Empty(); ++i) Run(1);
    Run(2);
    REQUIRE(app.WaitIdle(60));
    Run(3);
  }
  ExplorerSession& s() { return app.session(); }
  ExplorerSession::HitRect Rect(const std::string& name) {
    auto it = s().hit_rects.find(name);
    REQUIRE(it != s().hit_rects.end());
    return it->second;
  }
  const PlotLayout& Layout(const std::string& name) {
    auto it = s().plot_layouts.find(name);
    REQUIRE(it != s().plot_layouts.end());
    return it->second;
  }
  void Key(render::Key k) {
    driver.input().Push(render::InputEvent::KeyChange(k, true));
    driver.input().Push(render::InputEvent::KeyChange(k, false));
  }
};

}  // namespace

TEST_CASE("explorer: clicking the performance plot picks that iteration and arrows step",
          "[explorer]") {
  Explorer e;
  const int n = e.s().run().num_iterations();
  const PlotLayout& L = e.Layout("performance");
  const float y = 0.5f * (L.plot_y0 + L.plot_y1);
  e.driver.input().PushClick(static_cast<float>(L.xm.ToPixel(2)), y);
  e.Settle();
  CHECK(e.app.state().iteration == 2);
  e.driver.input().Push(render::InputEvent::MouseMove(5, 995));  // off the widgets
  e.Key(render::Key::kRight);
  e.Key(render::Key::kRight);
  e.Settle();
  CHECK(e.app.state().iteration == 4);
  e.Key(render::Key::kLeft);
  e.Settle();
  CHECK(e.app.state().iteration == 3);
  // the slice now shows pi_3 against Q_4, computed for the new iteration
  CHECK(e.s().slice().has_fitted == (3 + 1 < n));
  CHECK(e.s().slice().key.find("greedy@3") != std::string::npos);
  CHECK(e.s().slice().curves.xs.size() == 600);
}

TEST_CASE("explorer: dragging a held-variable slider moves the slice and recomputes",
          "[explorer]") {
  Explorer e;
  const auto r = e.Rect("fixed_x_dot");
  const std::string before = e.s().slice().key;
  CHECK(e.app.state().slice.fixed.x_dot == 0);
  // from the centre of the track (0) half way to its right end (+3): about +1.5
  e.driver.input().PushDrag(r.cx(), r.cy(), r.cx() + 0.25f * (r.x1 - r.x0), r.cy(), 0, 6);
  e.Settle();
  const double v = e.app.state().slice.fixed.x_dot;
  CHECK(v > 1.0);
  CHECK(v < 2.0);
  CHECK(e.s().slice().key != before);
  CHECK(e.s().slice().curves.xs.size() == 600);
  CHECK_FALSE(e.s().slice().stale);
}

TEST_CASE("explorer: clicking a slice dot plays its episode", "[explorer]") {
  Explorer e;
  const SliceView& v = e.s().slice();
  REQUIRE(v.curves.xs.size() == 600);
  const PlotLayout& L = e.Layout("slice");
  const int j = 300;
  e.app.state().show_fitted = false;  // only dots under the mouse
  e.Run(2);
  e.driver.input().PushClick(static_cast<float>(L.xm.ToPixel(v.curves.xs[j])),
                             static_cast<float>(L.ym.ToPixel(v.curves.q_right[j])));
  e.Settle();
  const ExplorerState& st = e.app.state();
  REQUIRE(st.player_index >= 0);
  CHECK(std::abs(st.player_index - j) <= 3);
  CHECK(st.player_level == -1);
  const Trajectory& t = e.s().trajectory();
  REQUIRE(t.steps() > 0);
  const double dot =
      st.player_action == 0 ? v.curves.q_left[st.player_index] : v.curves.q_right[st.player_index];
  CHECK(t.discounted.back() == dot);
  // playing advances the step counter frame by frame; the play button pauses
  e.Run(4);
  CHECK(e.app.state().player_step > 0);
  if (e.app.state().player_playing) {
    e.driver.input().PushClick(e.Rect("play").cx(), e.Rect("play").cy());
    e.Run(4);
    CHECK_FALSE(e.app.state().player_playing);
  }
}

TEST_CASE("explorer: find discontinuities, then a click on a jump nests the magnifier there",
          "[explorer]") {
  Explorer e;
  const size_t levels = e.app.state().magnifiers.size();  // the opening view has one
  REQUIRE(levels == 1);
  e.driver.input().PushClick(e.Rect("find_discontinuities").cx(),
                             e.Rect("find_discontinuities").cy());
  e.Settle();
  REQUIRE_FALSE(e.s().jumps.empty());
  const SliceJump j = e.s().jumps[0];
  CHECK(e.s().jumps_level == 0);
  e.driver.input().PushClick(e.Rect("jump0").cx(), e.Rect("jump0").cy());
  e.Settle();
  const ExplorerState& st = e.app.state();
  REQUIRE(st.magnifiers.size() == 2);
  const Range w = st.magnifiers[1].plot.limits.x;
  CHECK(w.lo <= j.x0);
  CHECK(w.hi >= j.x1);
  CHECK(st.magnifiers[0].plot.magnifier);  // level 0 shows level 1's rectangle
  REQUIRE(e.s().magnifier_views().size() == 2);
  const SliceView& m = e.s().magnifier_views()[1];
  CHECK(m.curves.xs.size() == 300);  // re-sampled inside the window
  CHECK(m.curves.xs.front() == w.lo);
  CHECK(st.magnifiers[1].plot.limits.y.Valid());
}

TEST_CASE("explorer: a scene saved after an interaction loads to the same state", "[explorer]") {
  test::TempDir dir;
  const std::string path = dir.path() + "/scene.json";
  std::string saved_state;
  {
    Explorer e;
    const PlotLayout& L = e.Layout("performance");
    e.driver.input().PushClick(static_cast<float>(L.xm.ToPixel(5)), 0.5f * (L.plot_y0 + L.plot_y1));
    e.Settle();
    REQUIRE(e.app.state().iteration == 5);
    e.app.state().policy.kind = PolicyKind::kAntiAngle;
    e.Settle();
    e.app.SaveScene(path);
    saved_state = StateToJson(e.app.state()).dump();
  }
  Explorer f;  // starts elsewhere (iteration = default)
  f.app.LoadScene(path);
  CHECK(StateToJson(f.app.state()).dump() == saved_state);
  CHECK(f.app.state().iteration == 5);
  f.Settle();
  CHECK(StateToJson(f.app.state()).dump() == saved_state);  // drawing does not move it
  CHECK(f.s().slice().key.find("anti-angle") != std::string::npos);
  CHECK(ExplorerApp::IsExplorerScene(f.app.SceneJson()));
  CHECK_FALSE(ExplorerApp::IsExplorerScene("{\"panels\": []}"));
}

TEST_CASE("explorer: every panel renders in every mode without asserting", "[explorer]") {
  Explorer e;
  ExplorerState& st = e.app.state();
  st.map_enabled = true;
  st.grid.nx = st.grid.ny = 24;
  st.policy.kind = PolicyKind::kEpsilonGreedy;
  st.policy.samples = 3;
  st.show_current_net = true;
  SetMagnifierWindow(&st, 1, WindowAround(0.03, st.magnifiers[0].plot.limits.x, 0.1));
  st.player_index = 10;
  e.Settle();
  CHECK(e.s().map_values().size() == 24u * 24u);
  CHECK(e.s().magnifier_views().size() == 2);
  for (PolicyKind k : {PolicyKind::kLeft, PolicyKind::kAntiAngle, PolicyKind::kGreedy}) {
    st.policy.kind = k;
    st.map_quantity =
        k == PolicyKind::kLeft ? GridQuantity::kGreedyAction : GridQuantity::kEpisodeLength;
    e.Settle();
    CHECK_FALSE(e.s().slice().stale);
  }
  st.iteration = e.s().run().num_iterations() - 1;  // no Q_{i+1}: no fitted lines or strip
  e.Settle();
  CHECK_FALSE(e.s().slice().has_fitted);
  e.driver.Resize(900, 700);  // small windows still draw
  e.Run(3);
  e.driver.Capture();
  CHECK(e.driver.image().width == 900);
}

TEST_CASE("explorer: qscope shot checks an explorer scene's state before the first image",
          "[explorer]") {
  test::TempDir dir;
  Explorer e;
  nlohmann::json scene = nlohmann::json::parse(e.app.SceneJson());
  scene["shared"]["explorer"]["slice"]["points"] = "many";
  const std::string file = dir.File("bad.json");
  WriteFileAtomic(file, scene.dump());
  const test::CommandResult r =
      test::RunQscope("shot --scene " + file + " --out " + dir.File("out"));
  INFO(r.output);
  CHECK(r.exit_code == 2);
  CHECK(r.output.find(file + ": /shared/explorer/slice/points: expected an integer") !=
        std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir.File("out/bad.png")));
}

TEST_CASE("explorer: scene hosts: the explorer's for explorer scenes, an App's otherwise",
          "[explorer]") {
  Explorer e;
  const nlohmann::json scene = nlohmann::json::parse(e.app.SceneJson());
  CHECK(ExplorerApp::IsExplorerSceneJson(scene));
  const auto host = SceneHostFor(scene);
  host->LoadScene(scene, "s.json");
  CHECK(host->width() == 1600);
  const nlohmann::json plain = nlohmann::json::parse(R"({"panels": [{"type": "nope"}]})");
  const auto app_host = SceneHostFor(plain);
  try {
    app_host->CheckScene(plain, "p.json");
    FAIL("no error");
  } catch (const JsonError& error) {
    CHECK(std::string(error.what())
              .find("p.json: /panels/0/type: expected a panel type (gallery, "
                    "qslice)") != std::string::npos);
  }
}

TEST_CASE("explorer: an iteration click drawn clicked panel first equals the frame drawn whole",
          "[explorer][damage]") {
  // the remote display's pipelining (FrameDriver::SetEarlyPart): the window under the pointer
  // is drawn, finished and handed out before the rest. Every early part and every capture
  // must equal the same frame drawn whole, and the click's first frame must show the new
  // iteration everywhere (panels drawn before the arrows included), not one frame late.
  struct Host {
    render::FrameDriver driver;
    ExplorerApp app{ExplorerOptions{.run_dir = "default", .num_threads = 2}};
    explicit Host(bool partial)
        : driver([&] {
            render::FrameDriverOptions o;
            o.width = 1280;
            o.height = 800;
            o.partial_redraw = partial;
            return o;
          }()) {
      app.state().slice.points = 600;
      app.state().horizon = 200;
      app.state().magnifier_points = 300;
    }
    void Frame() {
      driver.Frame([&] { app.Draw(); });
    }
  };
  Host early(true), whole(false);
  struct Part {
    render::PixelRect rect;
    render::RgbaImage image;
  };
  std::vector<Part> parts;
  early.driver.SetEarlyPart([&](const render::RgbaImage& image, render::PixelRect changed) {
    parts.push_back({changed, image});
  });
  int frames = 0;
  // the first click to each iteration computes its views in the background, and a result can
  // land in the middle of one session's frame and not the other's: the pictures are compared
  // once both iterations were visited (cache hits, answered within the frame that asks)
  bool compare = false;
  auto step = [&] {
    REQUIRE(early.app.WaitIdle(60));
    REQUIRE(whole.app.WaitIdle(60));
    parts.clear();
    early.Frame();
    whole.Frame();
    early.driver.Capture();
    whole.driver.Capture();
    ++frames;
    if (!compare) return size_t{0};
    const render::RgbaImage& a = early.driver.image();
    const render::RgbaImage& b = whole.driver.image();
    REQUIRE(a.pixels.size() == b.pixels.size());
    if (a.pixels != b.pixels) {
      const render::PixelRect d = render::ChangedRect(a, b);
      FAIL("frame " << frames << " differs from the whole frame in [" << d.x0 << ", " << d.x1
                    << ") x [" << d.y0 << ", " << d.y1 << ")");
    }
    for (const Part& p : parts) {
      for (int y = p.rect.y0; y < p.rect.y1; ++y) {
        REQUIRE(std::memcmp(p.image.At(p.rect.x0, y), b.At(p.rect.x0, y),
                            static_cast<size_t>(p.rect.x1 - p.rect.x0) * 4) == 0);
      }
    }
    return parts.size();
  };
  auto push = [&](const render::InputEvent& e) {
    early.driver.input().Push(e);
    whole.driver.input().Push(e);
  };
  for (int i = 0; i < 3; ++i) step();
  const int first = early.app.state().iteration;
  size_t early_parts = 0;
  for (int click = 0; click < 6; ++click) {
    compare = click >= 2;
    const auto r =
        early.app.session().hit_rects.at(click % 2 ? "iteration_prev" : "iteration_next");
    push(render::InputEvent::MouseMove(r.cx(), r.cy()));
    push(render::InputEvent::MouseButton(0, true));
    for (int i = 0; i < 4; ++i) step();
    push(render::InputEvent::MouseButton(0, false));
    const std::string slice_before = early.app.session().slice().net_key;
    early_parts += step();
    CHECK(early.app.state().iteration == first + (click % 2 ? 0 : 1));
    // the slice panel (drawn after the arrows' panel) took the new iteration in that frame
    CHECK(early.app.session().slice().net_key != slice_before);
    for (int i = 0; i < 6; ++i) early_parts += step();
  }
  CHECK(early_parts >= 2);  // the compared clicks drew in two passes
}
