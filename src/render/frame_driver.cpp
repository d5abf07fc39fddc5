#include "render/frame_driver.h"

#include <GL/osmesa.h>
#include <imgui.h>
#include <imgui_impl_opengl3.h>
#include <imgui_internal.h>  // the hovered window (early part)

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <vector>

#include "render/draw_damage.h"
#include "render/gl.h"
#include "render/paths.h"

namespace qscope::render {

float UiScaleForSize(int width, int height) {
  const float s = std::min(width / 1600.0f, height / 1000.0f);
  return std::clamp(s, 0.5f, 4.0f);
}

std::string FindFont() {
  std::vector<std::string> tried;
  if (const char* env = std::getenv("QSCOPE_FONT"); env && *env) {
    tried.emplace_back(env);
    if (std::ifstream(env).good()) return env;
  }
  const std::string system_font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  tried.push_back(system_font);
  if (std::ifstream(system_font).good()) return system_font;
  std::string path = FindDataFile("assets", "QSCOPE_ASSET_DIR", "fonts/DejaVuSans.ttf", &tried);
  if (!path.empty()) return path;
  std::string msg = "no TrueType font found (looked at";
  for (const auto& t : tried) msg += " " + t;
  throw RenderError(msg + "); install fonts-dejavu-core or set QSCOPE_FONT");
}

namespace {
using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// Splits `rects` (which do not overlap) into their parts inside the root window under the
// mouse (`first`) and outside it (`rest`); `first` stays empty when there is no such window.
void SplitAtHoveredWindow(const std::vector<PixelRect>& rects, std::vector<PixelRect>* first,
                          std::vector<PixelRect>* rest) {
  const ImGuiWindow* hovered = ImGui::GetCurrentContext()->HoveredWindow;
  if (!hovered) return;
  const ImRect w = hovered->RootWindow->Rect();
  const PixelRect focus{static_cast<int>(std::floor(w.Min.x)),
                        static_cast<int>(std::floor(w.Min.y)), static_cast<int>(std::ceil(w.Max.x)),
                        static_cast<int>(std::ceil(w.Max.y))};
  for (const PixelRect& r : rects) {
    const PixelRect in{std::max(r.x0, focus.x0), std::max(r.y0, focus.y0), std::min(r.x1, focus.x1),
                       std::min(r.y1, focus.y1)};
    if (in.Empty()) {
      rest->push_back(r);
      continue;
    }
    first->push_back(in);
    // what is left of r: the bands above and below `in`, and left and right of it
    const PixelRect parts[] = {{r.x0, r.y0, r.x1, in.y0},
                               {r.x0, in.y1, r.x1, r.y1},
                               {r.x0, in.y0, in.x0, in.y1},
                               {in.x1, in.y0, r.x1, in.y1}};
    for (const PixelRect& p : parts)
      if (!p.Empty()) rest->push_back(p);
  }
  if (rest->size() > kMaxDamageRects) *rest = MergeRects(std::move(*rest), kMaxDamageRects);
}

std::atomic<uint64_t> g_next_context_id{1};
thread_local uint64_t t_current_context_id = 0;
}  // namespace

uint64_t CurrentContextId() { return t_current_context_id; }

struct FrameDriver::Impl {
  FrameDriverOptions options;
  uint64_t context_id = g_next_context_id++;
  OSMesaContext context = nullptr;
  std::vector<uint8_t> buffer;  // OSMesa's colour buffer, rows top-down (OSMESA_Y_UP 0)
  int width = 0, height = 0;
  float scale = 0;
  std::string font_path;
  ImGuiContext* imgui = nullptr;
  ImFont* title_font = nullptr;
  long frames = 0;
  std::atomic<int> frames_owed{2};
  bool mouse_down[5] = {};
  bool clear_focus = false;  // a kFocusClear event: drop the focus in the next frame
  ImVec2 mouse_pos{-FLT_MAX, -FLT_MAX};
  DrawDamage damage;
  std::vector<PixelRect> undelivered;  // drawn since the last Capture (the frames' damage)
  FrameTimings timings;
  std::function<void(const RgbaImage&, PixelRect)> early_ready;  // SetEarlyPart
  std::vector<ImVector<ImDrawCmd>> saved_commands;               // one pass's unclipped commands

  // Makes this driver's GL and ImGui contexts current (several drivers may coexist).
  void MakeCurrent() {
    if (!OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
      throw RenderError("OSMesaMakeCurrent failed for " + std::to_string(width) + "x" +
                        std::to_string(height));
    }
    OSMesaPixelStore(OSMESA_Y_UP, 0);  // rows top-down in `buffer`, as RgbaImage has them
    t_current_context_id = context_id;
    if (imgui) ImGui::SetCurrentContext(imgui);
  }

  void BuildFonts() {
    ImGuiIO& io = ImGui::GetIO();
    io.Fonts->Clear();
    ImFontConfig config;
    config.OversampleH = 2;
    config.OversampleV = 1;
    const float px = std::max(options.min_font_px, std::round(options.base_font_px * scale));
    io.FontDefault = io.Fonts->AddFontFromFileTTF(font_path.c_str(), px, &config);
    title_font = io.Fonts->AddFontFromFileTTF(font_path.c_str(), std::round(px * 1.3f), &config);
    if (!io.FontDefault || !title_font)
      throw RenderError(font_path + ": cannot load TrueType font");
    ImGuiStyle style;
    if (options.dark_style)
      ImGui::StyleColorsDark(&style);
    else
      ImGui::StyleColorsLight(&style);
    style.ScaleAllSizes(scale);
    ImGui::GetStyle() = style;
  }

  void SetSize(int w, int h) {
    if (w < 1 || h < 1 || w > 16384 || h > 16384) {
      throw RenderError("image size " + std::to_string(w) + "x" + std::to_string(h) +
                        " out of range 1..16384");
    }
    width = w;
    height = h;
    buffer.assign(static_cast<size_t>(w) * h * 4, 0);
    MakeCurrent();
    ImGui::GetIO().DisplaySize = ImVec2(static_cast<float>(w), static_cast<float>(h));
    const float s = UiScaleForSize(w, h);
    if (s != scale) {
      scale = s;
      BuildFonts();
      if (frames > 0) {  // the backend exists: rebuild its font texture
        ImGui_ImplOpenGL3_DestroyFontsTexture();
        ImGui_ImplOpenGL3_CreateFontsTexture();
      }
    }
    frames_owed = std::max(frames_owed.load(), 2);
    damage.Invalidate();
  }

  // Clears `rects` and draws the frame inside them (its commands clipped to them).
  void Draw(ImDrawData* draw_data, const std::vector<PixelRect>& rects) {
    const auto gl_start = Clock::now();
    glViewport(0, 0, width, height);
    glEnable(GL_SCISSOR_TEST);
    const ImVec4 bg = ImGui::GetStyle().Colors[ImGuiCol_WindowBg];
    glClearColor(bg.x, bg.y, bg.z, 1.0f);  // alpha 1: PNGs must be opaque
    for (const PixelRect& r : rects) {
      glScissor(r.x0, height - r.y1, r.x1 - r.x0, r.y1 - r.y0);  // GL rows are bottom-up
      glClear(GL_COLOR_BUFFER_BIT);
      timings.pixels_drawn += static_cast<long long>(r.x1 - r.x0) * (r.y1 - r.y0);
    }
    if (!(rects.size() == 1 && rects[0].x0 == 0 && rects[0].y0 == 0 && rects[0].x1 == width &&
          rects[0].y1 == height)) {
      DrawDamage::ClipTo(draw_data, rects, width, height);
    }
    ImGui_ImplOpenGL3_RenderDrawData(draw_data);
    glDisable(GL_SCISSOR_TEST);
    timings.gl_ms += MsSince(gl_start);
  }
  void SaveCommands(const ImDrawData& draw_data) {
    saved_commands.resize(static_cast<size_t>(draw_data.CmdListsCount));
    for (int n = 0; n < draw_data.CmdListsCount; ++n)
      saved_commands[n] = draw_data.CmdLists[n]->CmdBuffer;
  }
  void RestoreCommands(ImDrawData* draw_data) {
    for (int n = 0; n < draw_data->CmdListsCount; ++n)
      draw_data->CmdLists[n]->CmdBuffer.swap(saved_commands[n]);
  }

  void Apply(const InputEvent& e) {
    ImGuiIO& io = ImGui::GetIO();
    switch (e.type) {
      case InputEvent::Type::kMouseMove:
        mouse_pos = ImVec2(e.x, e.y);
        break;
      case InputEvent::Type::kMouseLeave:
        mouse_pos = ImVec2(-FLT_MAX, -FLT_MAX);
        break;
      case InputEvent::Type::kMouseButton:
        if (e.button >= 0 && e.button < 5) mouse_down[e.button] = e.down;
        break;
      case InputEvent::Type::kWheel:
        io.MouseWheel += e.wheel_y;
        io.MouseWheelH += e.wheel_x;
        break;
      case InputEvent::Type::kKey: {
        const int k = static_cast<int>(e.key);
        if (k > 0 && k < static_cast<int>(Key::kCount)) io.KeysDown[k] = e.down;
        break;
      }
      case InputEvent::Type::kChar:
        io.AddInputCharacter(e.codepoint);
        break;
      case InputEvent::Type::kResize:
        SetSize(e.width, e.height);
        break;
      case InputEvent::Type::kFrameBreak:
        break;
      case InputEvent::Type::kFocusClear:
        clear_focus = true;
        break;
    }
    auto down = [&](Key k) { return io.KeysDown[static_cast<int>(k)]; };
    io.KeyCtrl = down(Key::kLeftCtrl) || down(Key::kRightCtrl);
    io.KeyShift = down(Key::kLeftShift) || down(Key::kRightShift);
    io.KeyAlt = down(Key::kLeftAlt) || down(Key::kRightAlt);
    io.KeySuper = down(Key::kLeftSuper) || down(Key::kRightSuper);
  }
};

FrameDriver::FrameDriver(const FrameDriverOptions& options) : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  d.options = options;
  d.font_path = options.font_path.empty() ? FindFont() : options.font_path;
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         0,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  d.context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!d.context) throw RenderError("OSMesa: cannot create an OpenGL 3.3 core context");
  IMGUI_CHECKVERSION();
  d.imgui = ImGui::CreateContext();
  ImGui::SetCurrentContext(d.imgui);  // CreateContext makes it current only when none is
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // state comes from scenes, never from imgui.ini
  io.LogFilename = nullptr;
  io.BackendPlatformName = "qscope_frame_driver";
  io.ConfigFlags |= ImGuiConfigFlags_NavEnableKeyboard;
  const std::pair<ImGuiKey, Key> key_map[] = {{ImGuiKey_Tab, Key::kTab},
                                              {ImGuiKey_LeftArrow, Key::kLeft},
                                              {ImGuiKey_RightArrow, Key::kRight},
                                              {ImGuiKey_UpArrow, Key::kUp},
                                              {ImGuiKey_DownArrow, Key::kDown},
                                              {ImGuiKey_PageUp, Key::kPageUp},
                                              {ImGuiKey_PageDown, Key::kPageDown},
                                              {ImGuiKey_Home, Key::kHome},
                                              {ImGuiKey_End, Key::kEnd},
                                              {ImGuiKey_Insert, Key::kInsert},
                                              {ImGuiKey_Delete, Key::kDelete},
                                              {ImGuiKey_Backspace, Key::kBackspace},
                                              {ImGuiKey_Space, Key::kSpace},
                                              {ImGuiKey_Enter, Key::kEnter},
                                              {ImGuiKey_Escape, Key::kEscape},
                                              {ImGuiKey_KeyPadEnter, Key::kKeypadEnter},
                                              {ImGuiKey_A, Key::kA},
                                              {ImGuiKey_C, Key::kC},
                                              {ImGuiKey_V, Key::kV},
                                              {ImGuiKey_X, Key::kX},
                                              {ImGuiKey_Y, Key::kY},
                                              {ImGuiKey_Z, Key::kZ}};
  for (const auto& [imgui_key, key] : key_map) io.KeyMap[imgui_key] = static_cast<int>(key);
  d.buffer.assign(4, 0);
  d.width = d.height = 1;
  d.MakeCurrent();
  d.SetSize(options.width, options.height);
  if (!ImGui_ImplOpenGL3_Init("#version 330 core"))
    throw RenderError("ImGui OpenGL3 backend: init failed");
}

static FrameDriverOptions SizedOptions(int width, int height) {
  FrameDriverOptions o;
  o.width = width;
  o.height = height;
  return o;
}

FrameDriver::FrameDriver(int width, int height) : FrameDriver(SizedOptions(width, height)) {}

FrameDriver::~FrameDriver() {
  Impl& d = *impl_;
  d.MakeCurrent();
  if (d.imgui) {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui::DestroyContext(d.imgui);
  }
  if (d.context) OSMesaDestroyContext(d.context);
  if (t_current_context_id == d.context_id) t_current_context_id = 0;
}

void FrameDriver::Frame(const std::function<void()>& draw) {
  Impl& d = *impl_;
  const auto start = Clock::now();
  d.MakeCurrent();
  const std::vector<InputEvent> events = input_.PopFrame();
  for (const InputEvent& e : events) d.Apply(e);
  if (!events.empty()) d.frames_owed = std::max(d.frames_owed.load(), 3);
  ImGuiIO& io = ImGui::GetIO();
  io.MousePos = d.mouse_pos;
  for (int b = 0; b < 5; ++b) io.MouseDown[b] = d.mouse_down[b];
  io.DeltaTime = static_cast<float>(d.options.time_step);
  ImGui_ImplOpenGL3_NewFrame();
  ImGui::NewFrame();
  if (d.clear_focus) {
    ImGui::SetWindowFocus(nullptr);  // also ends an active text field (ImGui::FocusWindow)
    d.clear_focus = false;
  }
  if (draw) draw();
  ImGui::Render();
  ImDrawData* draw_data = ImGui::GetDrawData();
  // only what changed is drawn: the rest of the buffer still holds the previous frame
  std::vector<PixelRect> rects = d.damage.Update(*draw_data, d.width, d.height);
  if (!d.options.partial_redraw) rects = {PixelRect{0, 0, d.width, d.height}};
  d.timings.imgui_ms += MsSince(start);
  if (!rects.empty()) {
    std::vector<PixelRect> first, rest;
    if (d.early_ready && image_.width == d.width && image_.height == d.height)
      SplitAtHoveredWindow(rects, &first, &rest);
    if (!first.empty() && !rest.empty()) {
      // two passes over the same draw data: the window under the pointer, finished and handed
      // out, then the rest (rasterised while the host sends the first)
      d.SaveCommands(*draw_data);
      d.Draw(draw_data, first);
      const PixelRect changed = FinishAndCopy(first);
      if (!changed.Empty()) d.early_ready(image_, changed);
      d.RestoreCommands(draw_data);
      d.Draw(draw_data, rest);
      d.undelivered.insert(d.undelivered.end(), rest.begin(), rest.end());
    } else {
      d.Draw(draw_data, rects);
      d.undelivered.insert(d.undelivered.end(), rects.begin(), rects.end());
    }
    ++d.timings.frames_drawn;
  }
  ++d.timings.frames;
  ++d.frames;
  if (d.frames_owed > 0) --d.frames_owed;
}

void FrameDriver::Settle(const std::function<void()>& draw, int frames) {
  for (int i = 0; i < std::max(1, frames); ++i) Frame(draw);
  Capture();
}

bool FrameDriver::Capture() {
  Impl& d = *impl_;
  const bool resized = image_.width != d.width || image_.height != d.height;
  if (resized) {
    image_.width = d.width;
    image_.height = d.height;
    image_.pixels.assign(d.buffer.size(), 0);
    d.undelivered = {{0, 0, d.width, d.height}};
  }
  changed_rect_ = {};
  if (d.undelivered.empty()) return false;  // nothing drawn since: no need to wait for GL
  std::vector<PixelRect> rects;
  rects.swap(d.undelivered);
  if (rects.size() > 1) rects = MergeRects(std::move(rects), kMaxDamageRects);
  d.MakeCurrent();
  PixelRect changed = FinishAndCopy(rects);
  if (resized) changed = {0, 0, d.width, d.height};
  if (changed.Empty()) return false;
  changed_rect_ = changed;
  return true;
}

PixelRect FrameDriver::FinishAndCopy(const std::vector<PixelRect>& rects) {
  Impl& d = *impl_;
  const auto start = Clock::now();
  glFinish();
  d.timings.finish_ms += MsSince(start);
  const auto copy_start = Clock::now();
  // copy what was drawn, alpha forced to 255, noting the bounds of what differs
  const auto* src = reinterpret_cast<const uint32_t*>(d.buffer.data());
  auto* dst = reinterpret_cast<uint32_t*>(image_.pixels.data());
  uint32_t opaque = 0;
  std::memset(reinterpret_cast<uint8_t*>(&opaque) + 3, 0xff, 1);  // the A byte of RGBA
  PixelRect changed{d.width, d.height, 0, 0};
  for (const PixelRect& r : rects) {
    for (int y = r.y0; y < r.y1; ++y) {
      const uint32_t* s = src + static_cast<size_t>(y) * d.width;
      uint32_t* t = dst + static_cast<size_t>(y) * d.width;
      int lo = -1, hi = -1;
      for (int x = r.x0; x < r.x1; ++x) {
        const uint32_t v = s[x] | opaque;
        if (v != t[x]) {
          t[x] = v;
          if (lo < 0) lo = x;
          hi = x;
        }
      }
      if (lo >= 0) {
        changed.x0 = std::min(changed.x0, lo);
        changed.x1 = std::max(changed.x1, hi + 1);
        changed.y0 = std::min(changed.y0, y);
        changed.y1 = std::max(changed.y1, y + 1);
      }
    }
  }
  d.timings.copy_ms += MsSince(copy_start);
  return changed.Empty() ? PixelRect{} : changed;
}

void FrameDriver::SetEarlyPart(std::function<void(const RgbaImage&, PixelRect)> ready) {
  impl_->early_ready = std::move(ready);
}

void FrameDriver::Screenshot(const std::function<void()>& draw, const std::string& png_path,
                             int frames) {
  Settle(draw, frames);
  WritePng(png_path, image_);
}

bool FrameDriver::WantsFrame() const { return !input_.Empty() || impl_->frames_owed > 0; }

void FrameDriver::RequestFrames(int frames) {
  int owed = impl_->frames_owed.load();
  while (owed < frames && !impl_->frames_owed.compare_exchange_weak(owed, frames)) {
  }
}

void FrameDriver::Resize(int width, int height) {
  impl_->MakeCurrent();
  impl_->SetSize(width, height);
}
int FrameDriver::width() const { return impl_->width; }
int FrameDriver::height() const { return impl_->height; }
const FrameTimings& FrameDriver::timings() const { return impl_->timings; }
float FrameDriver::ui_scale() const { return impl_->scale; }
void* FrameDriver::title_font() const { return impl_->title_font; }
long FrameDriver::frame_count() const { return impl_->frames; }
double FrameDriver::time() const { return impl_->frames * impl_->options.time_step; }

}  // namespace qscope::render
