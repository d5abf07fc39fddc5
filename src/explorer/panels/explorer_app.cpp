#include "explorer/panels/explorer_app.h"

#include <imgui.h>

#include "app/app.h"
#include "explorer/explorer_model.h"
#include "explorer/explorer_session.h"
#include "explorer/panels/explorer_panel.h"
#include "render/frame_driver.h"
#include "store/atomic_file.h"
#include "store/json_in.h"

namespace qscope::explorer {
namespace {

// The default layout (fractions of the image): performance and retraining on top, the slice
// and the magnifier on the left, policy, cart-pole and 2-D map on the right.
nlohmann::json DefaultPanels(bool with_retrain) {
  auto panel = [](const char* type, const char* title, double x, double y, double w, double h) {
    return nlohmann::json{{"type", type},
                          {"id", type},
                          {"title", title},
                          {"rect", {x, y, w, h}},
                          {"state", nlohmann::json::object()}};
  };
  nlohmann::json p = nlohmann::json::array();
  if (with_retrain) {
    p.push_back(
        panel("explorer_performance", "Policy performance per iteration", 0, 0, 0.38, 0.30));
    p.push_back(panel("explorer_retrain", "Retraining on saved targets", 0.38, 0, 0.25, 0.30));
  } else {
    p.push_back(
        panel("explorer_performance", "Policy performance per iteration", 0, 0, 0.63, 0.30));
  }
  p.push_back(panel("explorer_slice", "Q-slice", 0, 0.30, 0.63, 0.42));
  p.push_back(panel("explorer_magnifier", "Magnifier", 0, 0.72, 0.63, 0.28));
  p.push_back(panel("explorer_policy", "Policy and rollouts", 0.63, 0, 0.37, 0.30));
  p.push_back(panel("explorer_cartpole", "Cart-pole", 0.63, 0.30, 0.37, 0.30));
  p.push_back(panel("explorer_map", "2-D map", 0.63, 0.60, 0.37, 0.40));
  return p;
}

}  // namespace

// The explorer's part of a scene is the session's state, under "shared.explorer".
struct ExplorerApp::Impl final : app::SharedSceneState {
  std::unique_ptr<ExplorerSession> session;
  std::unique_ptr<app::App> app;  // after the session: its panels hold the session
  std::function<void()> wake;
  void* title_font = nullptr;

  void Check(const JsonIn& shared) const override { ExplorerSession::CheckSceneState(shared); }
  void Load(const JsonIn& shared) override { session->LoadSceneState(shared); }
  void Save(nlohmann::json* shared) const override { session->SaveSceneState(shared); }
  void Wake() const {
    if (wake) wake();
  }
};

ExplorerApp::ExplorerApp(const ExplorerOptions& options) : impl_(std::make_unique<Impl>()) {
  const std::string run = options.run_dir.empty() ? "default" : options.run_dir;
  impl_->session = std::make_unique<ExplorerSession>(run, options.num_threads);
  impl_->title_font = options.title_font;
  app::PanelTypes types = app::AppPanelTypes();
  AddExplorerPanels(&types, impl_->session.get());
  impl_->app = std::make_unique<app::App>(std::move(types));
  impl_->app->set_shared_state(impl_.get());
  const nlohmann::json scene = {{"size", {1600, 1000}},
                                {"shared", nlohmann::json::object()},
                                {"panels", DefaultPanels(impl_->session->run().has_retrain())}};
  impl_->app->LoadScene(scene, "(default layout)");
  if (options.opening_view) {
    // the collapse after a successful iteration (as the paper's 18 -> 19), a magnifier near
    // the centre and the player on theta = 0
    ExplorerState& st = impl_->session->state();
    st.iteration = DefaultIteration(impl_->session->run());
    SetMagnifierWindow(&st, 0, WindowAround(0.03, {st.slice.lo, st.slice.hi}, 0.1));
    st.player_level = -1;
    st.player_index = st.slice.points / 2;
  }
  impl_->session->SetOnResult([this] { impl_->Wake(); });
}

ExplorerApp::~ExplorerApp() { impl_->session->SetOnResult(nullptr); }

void ExplorerApp::Draw() {
  if (impl_->session->BeginFrame()) impl_->Wake();
  app::PanelContext ctx;
  ctx.ui_scale = ImGui::GetFontSize() / 16.0f;
  ctx.request_frames = [this](int) { impl_->Wake(); };
  impl_->app->Draw(ctx);
}

bool ExplorerApp::HasBackgroundWork() const {
  return impl_->session->Busy() || impl_->session->state().player_playing;
}

void ExplorerApp::SetWakeCallback(std::function<void()> wake) { impl_->wake = std::move(wake); }

bool ExplorerApp::WaitIdle(double timeout_seconds) {
  // submit what the current state asks for before waiting on it
  impl_->session->Update();
  return impl_->session->service().WaitIdle(timeout_seconds);
}

std::string ExplorerApp::SceneJson() const { return impl_->app->SaveScene().dump(2) + "\n"; }

void ExplorerApp::SaveScene(const std::string& path) const { WriteFileAtomic(path, SceneJson()); }

void ExplorerApp::ApplySceneJson(const std::string& text) {
  impl_->app->LoadScene(app::ParseSceneText(text, "scene"), "scene");
}

void ExplorerApp::LoadScene(const std::string& path) {
  impl_->app->LoadScene(app::ReadSceneFile(path), path);
  impl_->app->set_scene_path(path);
}

void ExplorerApp::LoadScene(const nlohmann::json& scene, const std::string& file) {
  impl_->app->LoadScene(scene, file);
}

void ExplorerApp::CheckScene(const nlohmann::json& scene, const std::string& file) const {
  impl_->app->CheckScene(scene, file);
}

bool ExplorerApp::IsExplorerScene(const std::string& text) {
  try {
    return IsExplorerSceneJson(ParseJsonText(text, "scene"));
  } catch (const JsonError&) {
    return false;  // not JSON (or nested too deep), so not an explorer scene
  }
}

bool ExplorerApp::IsExplorerSceneJson(const nlohmann::json& scene) {
  if (!scene.is_object()) return false;
  const auto shared = scene.find("shared");
  if (shared != scene.end() && shared->is_object() && shared->contains("explorer")) return true;
  const auto panels = scene.find("panels");
  if (panels == scene.end() || !panels->is_array()) return false;
  for (const auto& p : *panels) {
    if (!p.is_object()) continue;
    const auto type = p.find("type");
    if (type != p.end() && type->is_string() &&
        type->get<std::string>().rfind("explorer_", 0) == 0) {
      return true;
    }
  }
  return false;
}

std::vector<app::ViewFileText> ExplorerApp::ViewFiles() const {
  std::vector<app::ViewFileText> files = impl_->app->ViewFiles();
  nlohmann::json widgets = {{"size", {impl_->app->state().width, impl_->app->state().height}},
                            {"widgets", nlohmann::json::object()},
                            {"plots", nlohmann::json::object()}};
  for (const auto& [name, r] : impl_->session->hit_rects)
    widgets["widgets"][name] = {r.x0, r.y0, r.x1, r.y1};
  widgets["titles"] = nlohmann::json::object();
  for (const auto& [name, L] : impl_->session->plot_layouts) {
    widgets["plots"][name] = {L.plot_x0, L.plot_y0, L.plot_x1, L.plot_y1};
    // the title's box, the whole plot's box (axes and labels included), shortened or not
    widgets["titles"][name] = {{"box", {L.title_x0, L.title_y0, L.title_x1, L.title_y1}},
                               {"plot", {L.x0, L.y0, L.x1, L.y1}},
                               {"shortened", L.title_shortened}};
  }
  files.push_back({"widgets.json", "where the widgets and plot areas are (pixels)",
                   "application/json", widgets.dump(2) + "\n"});
  return files;
}

ExplorerSession& ExplorerApp::session() { return *impl_->session; }
const ExplorerSession& ExplorerApp::session() const { return *impl_->session; }
ExplorerState& ExplorerApp::state() { return impl_->session->state(); }
const ExplorerState& ExplorerApp::state() const { return impl_->session->state(); }
app::App& ExplorerApp::app() { return *impl_->app; }
const app::App& ExplorerApp::app() const { return *impl_->app; }

namespace {

// `qscope shot` of an explorer scene: the explorer on the scene's run, from the state's
// defaults (the scene states the view).
class ExplorerSceneHost final : public app::SceneHost {
 public:
  explicit ExplorerSceneHost(const ExplorerOptions& options) : explorer_(options) {}
  void CheckScene(const nlohmann::json& scene, const std::string& file) const override {
    explorer_.CheckScene(scene, file);
  }
  void LoadScene(const nlohmann::json& scene, const std::string& file) override {
    explorer_.LoadScene(scene, file);
  }
  int width() const override { return explorer_.app().state().width; }
  int height() const override { return explorer_.app().state().height; }
  void Draw(float) override { explorer_.Draw(); }
  bool Busy() const override { return explorer_.session().Busy(); }
  float MinFontPx() const override { return render::kUiMinFontPx; }
  std::vector<std::string> ExportPlots(const std::string& dir,
                                       const std::string& prefix) const override {
    return explorer_.app().ExportPlots(dir, prefix);
  }

 private:
  ExplorerApp explorer_;
};

}  // namespace

std::unique_ptr<app::SceneHost> SceneHostFor(const nlohmann::json& scene) {
  if (!ExplorerApp::IsExplorerSceneJson(scene)) return app::MakeAppSceneHost(app::AppPanelTypes());
  ExplorerOptions options;
  options.opening_view = false;
  const nlohmann::json::json_pointer run("/shared/explorer/run");
  if (scene.contains(run) && scene[run].is_string())
    options.run_dir = scene[run].get<std::string>();
  return std::make_unique<ExplorerSceneHost>(options);
}

}  // namespace qscope::explorer
