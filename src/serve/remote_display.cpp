// Sections: logging | the VNC screen | viewer admission (front threads) | client callbacks
// (client threads) | housekeeping and publishing (render thread) | construction | render loop |
// accessors.
#include "serve/remote_display.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <pthread.h>
#include <rfb/rfb.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <system_error>

#include "render/frame_driver.h"
#include "render/input_queue.h"
#include "serve/event_log.h"
#include "serve/keysym_text.h"
#include "serve/login_guard.h"
#include "serve/unique_fd.h"
#include "serve/viewer_gate.h"
#include "serve/vnc_front.h"
#include "serve/web_front.h"

namespace qscope::serve {
namespace {

using render::InputEvent;
using Clock = std::chrono::steady_clock;

// ---- logging: LibVNCServer logs every connection detail; keep it behind --verbose ----------
std::atomic<bool> g_vnc_verbose{false};

void VncLog(const char* format, ...) {
  if (!g_vnc_verbose) return;
  va_list args;
  va_start(args, format);
  std::fputs("qscope serve: vnc: ", stderr);
  std::vfprintf(stderr, format, args);
  va_end(args);
}

// A 12x19 arrow (LibVNCServer's default cursor is a tiny cross).
const char kArrowShape[] =
    "x           "
    "xx          "
    "x.x         "
    "x..x        "
    "x...x       "
    "x....x      "
    "x.....x     "
    "x......x    "
    "x.......x   "
    "x........x  "
    "x.....xxxxx "
    "x..x..x     "
    "x.x x..x    "
    "xx  x..x    "
    "x    x..x   "
    "     x..x   "
    "      x..x  "
    "      x..x  "
    "       xx   ";

// LibVNCServer's screen and what hangs on it (cursor, password list), and the count of its
// clients and of viewers still in rfbNewClient. The destructor closes every client, waits
// (bounded) for their threads and frees the screen; a client thread that does not finish still
// points into the screen, so then the screen is leaked rather than freed under it.
struct VncScreen {
  rfbScreenInfoPtr screen = nullptr;
  rfbCursorPtr cursor = nullptr;
  std::vector<char*> password_list;  // null-terminated, for rfbCheckPasswordByList
  std::mutex mutex;
  std::condition_variable cv;
  int clients = 0;     // LibVNCServer clients alive (newClientHook .. clientGoneHook)
  int handshakes = 0;  // threads inside rfbNewClient

  VncScreen() = default;
  VncScreen(const VncScreen&) = delete;
  VncScreen& operator=(const VncScreen&) = delete;

  // Closes every client and waits up to `timeout` for them and for running handshakes.
  bool CloseAllAndWait(std::chrono::milliseconds timeout) {
    if (!screen) return true;
    rfbClientIteratorPtr it = rfbGetClientIterator(screen);
    while (rfbClientPtr cl = rfbClientIteratorNext(it)) rfbCloseClient(cl);
    rfbReleaseClientIterator(it);
    std::unique_lock<std::mutex> lock(mutex);
    return cv.wait_for(lock, timeout, [&] { return clients == 0 && handshakes == 0; });
  }

  ~VncScreen() {
    if (!screen) return;
    if (CloseAllAndWait(std::chrono::seconds(5))) {
      screen->cursor = nullptr;
      rfbScreenCleanup(screen);
      if (cursor) rfbFreeCursor(cursor);
      for (char* p : password_list) free(p);
    }
  }
};

// The peer of the viewer whose rfbNewClient runs on this thread (newClientHook runs inside it).
thread_local const std::string* t_admitting_peer = nullptr;

}  // namespace

struct RemoteDisplay::Impl : ViewerGate {
  ServeOptions options;
  ServeApp app;
  ServeSecrets secrets;
  std::string desktop_name = "qscope";
  std::string host_for_url;
  EventLog log;
  std::unique_ptr<LoginGuard> login_guard;  // made from options.limits
  FrontStats front_stats;
  std::unique_ptr<TlsCredentials> tls;

  // framebuffer as served; the render thread writes it, client output threads read it (declared
  // before the screen: it must outlive every client thread)
  std::vector<uint8_t> fb, retired_fb;
  int fb_width = 0, fb_height = 0;
  mutable std::mutex fb_mutex;  // guards fb contents for Snapshot() against the render thread

  std::atomic<render::FrameDriver*> driver{nullptr};
  std::atomic<bool> stop{false};
  std::mutex wake_mutex;
  std::condition_variable wake_cv;
  bool woken = false;

  // requests for the view's files (web front threads), answered by the render thread
  struct ViewRequest {
    std::string name;
    bool done = false;
    ViewAnswer answer;
  };
  std::mutex view_mutex;
  std::condition_variable view_cv;
  std::vector<std::shared_ptr<ViewRequest>> view_requests;

  std::mutex pointer_mutex;
  int pointer_x = -1, pointer_y = -1;  // the last pointer position pushed, of any viewer
  const void* focus_owner = nullptr;   // the viewer whose press last set the keyboard focus

  std::mutex resize_mutex;
  int resize_w = 0, resize_h = 0;  // pending remote resize (0 = none)

  std::atomic<long> frames_rendered{0}, updates_marked{0}, clients_accepted{0}, input_events{0},
      input_dropped{0}, resizes{0}, render_us{0}, capture_us{0}, login_failures{0},
      login_backoff_refusals{0}, handshake_timeouts{0}, rects_marked{0}, input_wait_us{0},
      button_events{0};
  // when the oldest button change not yet taken by a frame was pushed (0: none waiting)
  std::atomic<long long> button_pushed_ns{0};
  std::atomic<long long> pixels_marked{0};
  mutable std::mutex viewers_mutex;
  int viewers = 0;  // places taken (relays running)

  // declared after everything the callbacks and relays use: destroyed first
  VncScreen vnc;
  std::unique_ptr<WebFront> web;
  std::unique_ptr<VncFront> native;

  ~Impl() override {
    // the fronts first (their relays end, LibVNCServer's clients see their sockets close), then
    // the screen (VncScreen's destructor)
    web.reset();
    native.reset();
  }

  void Wake() {
    {
      std::lock_guard<std::mutex> lock(wake_mutex);
      woken = true;
    }
    wake_cv.notify_one();
  }

  void Push(const InputEvent& e) {
    render::FrameDriver* d = driver.load();
    if (!d) return;
    d->input().Push(e);
    ++input_events;
    if (e.type == InputEvent::Type::kMouseButton) {
      long long expected = 0;
      button_pushed_ns.compare_exchange_strong(
          expected,
          std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
              .count());
    }
  }

  // ---- the view's files (front threads ask, the render thread answers) ---------------------
  ViewAnswer FetchView(const std::string& name) {
    auto request = std::make_shared<ViewRequest>();
    request->name = name;
    {
      std::lock_guard<std::mutex> lock(view_mutex);
      if (!stop) view_requests.push_back(request);
    }
    Wake();
    std::unique_lock<std::mutex> lock(view_mutex);
    view_cv.wait_for(lock, std::chrono::seconds(20), [&] { return request->done || stop.load(); });
    if (request->done) return request->answer;
    ViewAnswer busy;
    busy.status = 503;
    busy.error = stop ? "the server is stopping" : "the view did not answer in time; try again";
    return busy;
  }

  // Answers the waiting requests (render thread, between frames): the picture as served, then
  // the app's files.
  void AnswerViewRequests() {
    std::vector<std::shared_ptr<ViewRequest>> requests;
    {
      std::lock_guard<std::mutex> lock(view_mutex);
      requests.swap(view_requests);
    }
    if (requests.empty()) return;
    std::vector<ViewFile> files;
    try {
      ViewFile png{"screen.png", "the picture", "image/png", ""};
      {
        std::lock_guard<std::mutex> lock(fb_mutex);
        render::RgbaImage image;
        image.width = fb_width;
        image.height = fb_height;
        image.pixels = fb;
        png.body = render::EncodePng(image);
      }
      files.push_back(std::move(png));
      // the server's counters (for the latency benchmark's breakdown)
      const render::FrameTimings t =
          driver.load() ? driver.load()->timings() : render::FrameTimings{};
      const nlohmann::json counters = {
          {"frames_rendered", frames_rendered.load()},
          {"render_ms", render_us.load() / 1000.0},
          {"capture_ms", capture_us.load() / 1000.0},
          {"input_wait_ms", input_wait_us.load() / 1000.0},
          {"button_events", button_events.load()},
          {"frames_drawn", t.frames_drawn},
          {"pixels_drawn", t.pixels_drawn},
          {"imgui_ms", t.imgui_ms},
          {"gl_ms", t.gl_ms},
          {"finish_ms", t.finish_ms},
          {"copy_ms", t.copy_ms},
          {"updates_marked", updates_marked.load()},
          {"rects_marked", rects_marked.load()},
          {"pixels_marked", pixels_marked.load()},
          {"bytes_to_viewers", front_stats.relay.bytes_to_viewers.load()}};
      files.push_back({"server_stats.json", "the server's counters", "application/json",
                       counters.dump(2) + "\n"});
      if (app.view_files) {
        for (ViewFile& f : app.view_files()) files.push_back(std::move(f));
      }
    } catch (const std::exception& e) {
      for (auto& r : requests) {
        r->answer.status = 500;
        r->answer.error = std::string("cannot save the view: ") + e.what();
      }
      files.clear();
    }
    for (auto& r : requests) {
      if (r->answer.status == 500) continue;
      if (r->name.empty()) {
        nlohmann::json index = {{"files", nlohmann::json::array()}};
        for (const ViewFile& f : files) {
          index["files"].push_back({{"name", f.name},
                                    {"what", f.what},
                                    {"type", f.content_type},
                                    {"bytes", f.body.size()}});
        }
        r->answer.file = {"", "the index", "application/json", index.dump()};
        continue;
      }
      const auto it = std::find_if(files.begin(), files.end(),
                                   [&](const ViewFile& f) { return f.name == r->name; });
      if (it == files.end()) {
        r->answer.status = 404;
        r->answer.error = "the view has no file " + r->name + " (see /view/)";
      } else {
        r->answer.file = *it;
      }
    }
    {
      std::lock_guard<std::mutex> lock(view_mutex);
      for (auto& r : requests) r->done = true;
    }
    view_cv.notify_all();
  }

  // ---- viewer admission (front threads) ---------------------------------------------------
  bool Full() const override {
    std::lock_guard<std::mutex> lock(viewers_mutex);
    return viewers >= options.max_viewers;
  }

  Admission Admit(const std::string& peer, const char* via) override {
    Admission a;
    if (stop) {
      a.refusal = "the server is stopping";
      return a;
    }
    const auto wait = login_guard->Wait(peer, LoginGuard::Clock::now());
    if (wait.count() > 0) {
      a.refusal = "too many failed logins from " + peer + "; try again in " + FormatWait(wait);
      log.Note("backoff-refused " + peer, "refused a viewer from " + peer +
                                              " during its login back-off (" + FormatWait(wait) +
                                              " left)");
      return a;
    }
    {
      std::lock_guard<std::mutex> lock(viewers_mutex);
      if (viewers >= options.max_viewers) {
        a.refusal = "all " + std::to_string(options.max_viewers) +
                    " viewer places are taken; try again later";
        log.Note("viewers-full", "refused a viewer from " + peer + ": all " +
                                     std::to_string(options.max_viewers) +
                                     " places are taken (--max-viewers)");
        return a;
      }
      ++viewers;
    }
    a.place = std::shared_ptr<void>(nullptr, [this](void*) {
      std::lock_guard<std::mutex> lock(viewers_mutex);
      --viewers;
    });
    auto [ours, theirs] = MakeSocketPair();
    // LibVNCServer keeps its sockets in fd_sets: a descriptor past FD_SETSIZE would overflow them
    if (theirs.get() >= FD_SETSIZE) {
      a.place.reset();
      a.refusal = "the server has too many open files";
      log.Note("fd-setsize", "refused a viewer: descriptors beyond FD_SETSIZE");
      return a;
    }
    {
      std::lock_guard<std::mutex> lock(vnc.mutex);
      ++vnc.handshakes;
    }
    const int fd = theirs.Release();
    const std::string peer_copy = peer;
    try {
      std::thread([this, fd, peer_copy] {
        // rfbNewClient waits ~100 ms for a WebSocket or TLS hello (none comes: the relay holds
        // the viewer's bytes until the protocol version has been sent), then sends it
        t_admitting_peer = &peer_copy;
        rfbClientPtr cl = rfbNewClient(vnc.screen, fd);
        t_admitting_peer = nullptr;
        if (cl && !cl->onHold) {
          if (auto* st = static_cast<ClientState*>(cl->clientData)) st->thread_started = true;
          rfbStartOnHoldClient(cl);
        }
        std::lock_guard<std::mutex> lock(vnc.mutex);
        --vnc.handshakes;
        vnc.cv.notify_all();
      }).detach();
    } catch (const std::system_error&) {
      close(fd);
      std::lock_guard<std::mutex> lock(vnc.mutex);
      --vnc.handshakes;
      a.place.reset();
      a.refusal = "the server cannot start another thread";
      return a;
    }
    (void)via;
    a.vnc = std::move(ours);
    return a;
  }

  // ---- client callbacks: run on LibVNCServer's client threads -----------------------------
  struct ClientState {
    std::string peer;  // the viewer's address (as the front saw it)
    Clock::time_point connected_at;
    int buttons = 0;     // last RFB button mask
    int x = -1, y = -1;  // last pointer position pushed
    bool ctrl = false, alt = false, super = false;
    bool thread_started = false;  // rfbStartOnHoldClient ran: the client has its own input thread
  };

  static Impl* Of(rfbClientPtr cl) { return static_cast<Impl*>(cl->screen->screenData); }

  static enum rfbNewClientAction OnNewClient(rfbClientPtr cl) {
    Impl* self = Of(cl);
    auto* st = new ClientState;
    st->peer = t_admitting_peer ? *t_admitting_peer : "?";
    st->connected_at = Clock::now();
    cl->clientData = st;
    cl->clientGoneHook = OnClientGone;
    ++self->clients_accepted;
    int now;
    {
      std::lock_guard<std::mutex> lock(self->vnc.mutex);
      now = ++self->vnc.clients;
    }
    VncLog("client %s connected (%d now)\n", st->peer.c_str(), now);
    // the fronts count places; this only backs them up
    if (now > self->options.max_viewers + 4 || self->stop) return RFB_CLIENT_REFUSE;
    return RFB_CLIENT_ACCEPT;
  }

  static void OnClientGone(rfbClientPtr cl) {
    Impl* self = Of(cl);
    auto* st = static_cast<ClientState*>(cl->clientData);
    if (st) {
      // a viewer that vanishes mid-drag must not leave a button held for everybody else
      static const int kImGuiButton[3] = {0, 2, 1};  // RFB bits: left, middle, right
      for (int b = 0; b < 3; ++b) {
        if (st->buttons & (1 << b)) self->Push(InputEvent::MouseButton(kImGuiButton[b], false));
      }
      // LibVNCServer 0.9.14 neither joins nor detaches a client's input thread (only its own
      // rfbShutdownServer would): every finished viewer would leave its stack behind (~13 kB
      // RSS per connection, seen in the soak test). This hook runs at the end of that thread.
      if (st->thread_started && pthread_equal(pthread_self(), cl->client_thread))
        pthread_detach(pthread_self());
      {
        std::lock_guard<std::mutex> lock(self->pointer_mutex);
        if (self->focus_owner == st) self->focus_owner = nullptr;
      }
      delete st;
      cl->clientData = nullptr;
      self->Wake();
    }
    {
      std::lock_guard<std::mutex> lock(self->vnc.mutex);
      --self->vnc.clients;
    }
    self->vnc.cv.notify_all();
  }

  // The VNC password check behind the login back-off: an attempt during a back-off is refused
  // unchecked; a wrong password doubles the wait (per address); a good one clears it.
  static rfbBool OnCheckPassword(rfbClientPtr cl, const char* response, int len) {
    Impl* self = Of(cl);
    auto* st = static_cast<ClientState*>(cl->clientData);
    const std::string peer = st ? st->peer : "?";
    const auto now = LoginGuard::Clock::now();
    if (self->login_guard->Wait(peer, now).count() > 0) {
      ++self->login_backoff_refusals;
      self->log.Note("backoff-check " + peer,
                     "refused a VNC login from " + peer + " unchecked: it is in its back-off");
      return FALSE;
    }
    const rfbBool ok = rfbCheckPasswordByList(cl, response, len);
    if (ok) {
      self->login_guard->Succeeded(peer);
    } else {
      ++self->login_failures;
      self->login_guard->Failed(peer, now);
    }
    return ok;
  }

  static void OnPointer(int mask, int x, int y, rfbClientPtr cl) {
    Impl* self = Of(cl);
    auto* st = static_cast<ClientState*>(cl->clientData);
    if (!st) return;
    if (cl->viewOnly) {  // LibVNCServer already drops these; kept as a second lock on the door
      ++self->input_dropped;
      return;
    }
    x = std::clamp(x, 0, std::max(0, cl->screen->width - 1));
    y = std::clamp(y, 0, std::max(0, cl->screen->height - 1));
    // the pointer is shared: this viewer's events happen at its own position, so move there
    // whenever the last move pushed (by any viewer) was elsewhere; the move and the buttons go
    // in together, so another viewer's move cannot slip between them
    std::unique_lock<std::mutex> lock(self->pointer_mutex);
    if (x != self->pointer_x || y != self->pointer_y) {
      self->Push(InputEvent::MouseMove(static_cast<float>(x), static_cast<float>(y)));
      self->pointer_x = x;
      self->pointer_y = y;
    }
    st->x = x;
    st->y = y;
    if ((mask & ~st->buttons & 7) != 0) self->focus_owner = st;
    static const int kImGuiButton[3] = {0, 2, 1};
    for (int b = 0; b < 3; ++b) {
      const bool was = st->buttons & (1 << b), is = mask & (1 << b);
      if (was != is) self->Push(InputEvent::MouseButton(kImGuiButton[b], is));
    }
    // wheel: buttons 4-7 pressed and released per notch; count presses
    const int pressed = mask & ~st->buttons;
    if (pressed & 8) self->Push(InputEvent::Wheel(0, 1));
    if (pressed & 16) self->Push(InputEvent::Wheel(0, -1));
    if (pressed & 32) self->Push(InputEvent::Wheel(-1, 0));
    if (pressed & 64) self->Push(InputEvent::Wheel(1, 0));
    st->buttons = mask;
    lock.unlock();
    rfbDefaultPtrAddEvent(mask, x, y, cl);  // cursor position for the other viewers
    self->Wake();
  }

  static void OnKey(rfbBool down, rfbKeySym keysym, rfbClientPtr cl) {
    Impl* self = Of(cl);
    auto* st = static_cast<ClientState*>(cl->clientData);
    if (!st) return;
    if (cl->viewOnly) {
      ++self->input_dropped;
      return;
    }
    // keys go where this viewer last clicked: if another viewer's press set the focus since,
    // it is dropped first (keys then reach the panels' own shortcuts, not that viewer's field)
    if (down) {
      std::lock_guard<std::mutex> lock(self->pointer_mutex);
      if (self->focus_owner != st) {
        if (self->focus_owner) self->Push(InputEvent::FocusClear());
        self->focus_owner = st;
      }
    }
    const render::Key key = render::KeyFromKeysym(keysym);
    switch (key) {
      case render::Key::kLeftCtrl:
      case render::Key::kRightCtrl:
        st->ctrl = down;
        break;
      case render::Key::kLeftAlt:
      case render::Key::kRightAlt:
        st->alt = down;
        break;
      case render::Key::kLeftSuper:
      case render::Key::kRightSuper:
        st->super = down;
        break;
      default:
        break;
    }
    if (key != render::Key::kNone) self->Push(InputEvent::KeyChange(key, down));
    if (down && !st->ctrl && !st->alt && !st->super) {
      if (const uint32_t cp = TextFromKeysym(keysym)) self->Push(InputEvent::Char(cp));
    }
    self->Wake();
  }

  static int OnSetDesktopSize(int width, int height, int /*num_screens*/,
                              rfbExtDesktopScreen* /*screens*/, rfbClientPtr cl) {
    Impl* self = Of(cl);
    if (cl->viewOnly) {
      ++self->input_dropped;
      return rfbExtDesktopSize_ResizeProhibited;
    }
    if (width < 64 || height < 64 || width > 8192 || height > 8192)
      return rfbExtDesktopSize_InvalidScreenLayout;
    {
      std::lock_guard<std::mutex> lock(self->resize_mutex);
      self->resize_w = width;
      self->resize_h = height;
    }
    self->Wake();
    return rfbExtDesktopSize_Success;
  }

  // ---- housekeeping (render thread, at least every 100 ms) --------------------------------
  // LibVNCServer gives the pointer to whichever client holds a button, before it checks
  // viewOnly: a view-only viewer holding a button down would lock everybody else's pointer out.
  // And a viewer that never finishes the RFB handshake (password) would hold its place for
  // ever: it is closed after rfb_handshake_timeout_ms. The iterator keeps each client alive.
  void Sweep() {
    const auto now = Clock::now();
    const auto handshake_limit = std::chrono::milliseconds(options.limits.rfb_handshake_timeout_ms);
    rfbClientIteratorPtr it = rfbGetClientIterator(vnc.screen);
    while (rfbClientPtr cl = rfbClientIteratorNext(it)) {
      if (cl == vnc.screen->pointerClient && cl->viewOnly) {
        vnc.screen->pointerClient = nullptr;
        ++input_dropped;
      }
      auto* st = static_cast<ClientState*>(cl->clientData);
      if (st && cl->state != rfbClientRec::RFB_NORMAL && cl->sock != RFB_INVALID_SOCKET &&
          now - st->connected_at > handshake_limit) {
        ++handshake_timeouts;
        log.Note("handshake-timeout", "closed a viewer from " + st->peer +
                                          " that did not finish the VNC handshake in time");
        st->connected_at = now + std::chrono::hours(24);  // once
        rfbCloseClient(cl);
      }
    }
    rfbReleaseClientIterator(it);
  }

  // ---- render thread ---------------------------------------------------------------------
  // Copies the changed tiles of the capture (inside `r`, the bounding box of the change) into
  // the served framebuffer and marks them: several small rectangles rather than one box that
  // spans the screen when, say, a line at the top and a plot at the bottom changed. Runs of
  // changed tiles on one tile row go as one rectangle.
  static constexpr int kTile = 64;  // pixels
  void Publish(const render::RgbaImage& image, render::PixelRect r) {
    if (image.width != fb_width || image.height != fb_height) {
      SwitchFramebuffer(image);
      return;
    }
    std::vector<render::PixelRect> marked;
    {
      std::lock_guard<std::mutex> lock(fb_mutex);
      const size_t row = static_cast<size_t>(fb_width) * 4;
      for (int ty = r.y0 / kTile * kTile; ty < r.y1; ty += kTile) {
        const int y0 = std::max(ty, r.y0), y1 = std::min(ty + kTile, r.y1);
        int run_x0 = -1, run_x1 = -1;
        for (int tx = r.x0 / kTile * kTile; tx < r.x1; tx += kTile) {
          const int x0 = std::max(tx, r.x0), x1 = std::min(tx + kTile, r.x1);
          const size_t bytes = static_cast<size_t>(x1 - x0) * 4;
          bool changed = false;
          for (int y = y0; y < y1 && !changed; ++y)
            changed = std::memcmp(&fb[y * row + x0 * 4], image.At(x0, y), bytes) != 0;
          if (changed) {
            for (int y = y0; y < y1; ++y)
              std::memcpy(&fb[y * row + x0 * 4], image.At(x0, y), bytes);
            if (run_x1 != x0) {
              if (run_x0 >= 0) marked.push_back({run_x0, y0, run_x1, y1});
              run_x0 = x0;
            }
            run_x1 = x1;
          }
        }
        if (run_x0 >= 0) marked.push_back({run_x0, y0, run_x1, y1});
      }
    }
    long long pixels = 0;
    for (const render::PixelRect& m : marked) {
      rfbMarkRectAsModified(vnc.screen, m.x0, m.y0, m.x1, m.y1);
      pixels += static_cast<long long>(m.x1 - m.x0) * (m.y1 - m.y0);
    }
    rects_marked += static_cast<long>(marked.size());
    pixels_marked += pixels;
    ++updates_marked;
  }

  // A new size: a new buffer. rfbNewFramebuffer (0.9.14) takes each client's sendMutex itself,
  // so no encoder reads the old pointer with the new dimensions; the previous buffer is still
  // kept until the next switch in case a scaled-screen or cursor path looks at it late.
  void SwitchFramebuffer(const render::RgbaImage& image) {
    std::vector<uint8_t> next(image.pixels.begin(), image.pixels.end());
    {
      std::lock_guard<std::mutex> lock(fb_mutex);
      retired_fb.swap(fb);
      fb.swap(next);
      fb_width = image.width;
      fb_height = image.height;
      rfbNewFramebuffer(vnc.screen, reinterpret_cast<char*>(fb.data()), fb_width, fb_height, 8, 3,
                        4);
    }
    ++resizes;
    ++updates_marked;
  }

  void StopFronts() {
    if (web) web->Shutdown();
    if (native) native->Shutdown();
  }
};

// ---- construction -------------------------------------------------------------------------

RemoteDisplay::RemoteDisplay(const ServeOptions& options, ServeApp app)
    : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  if (!app.draw) throw std::invalid_argument("RemoteDisplay: ServeApp::draw is empty");
  d.options = options;
  d.app = std::move(app);
  d.secrets = ValidateServeOptions(options, &warnings_);
  const ServeLimits& limits = options.limits;
  d.login_guard =
      std::make_unique<LoginGuard>(std::chrono::milliseconds(limits.login_backoff_ms),
                                   std::chrono::milliseconds(limits.login_backoff_max_ms), &d.log);
  g_vnc_verbose = options.verbose;
  rfbLog = VncLog;
  rfbErr = VncLog;
  rfbMaxClientWait = 5000;  // ms a half-sent message may stall its client thread (default 20 s)
  if (!options.tls_cert.empty())
    d.tls = std::make_unique<TlsCredentials>(options.tls_cert, options.tls_key);

  std::string host = options.listen == "localhost" ? "127.0.0.1" : options.listen;
  char hostname[256] = {};
  gethostname(hostname, sizeof hostname - 1);
  if (host == "0.0.0.0" || host == "::") host = hostname;
  d.host_for_url = host.find(':') != std::string::npos ? "[" + host + "]" : host;

  // the framebuffer starts grey at the requested size; Run() replaces it with the first frame
  d.fb_width = options.width;
  d.fb_height = options.height;
  d.fb.assign(static_cast<size_t>(d.fb_width) * d.fb_height * 4, 128);
  int argc = 0;
  d.vnc.screen = rfbGetScreen(&argc, nullptr, d.fb_width, d.fb_height, 8, 3, 4);
  if (!d.vnc.screen) throw std::runtime_error("rfbGetScreen failed");
  rfbScreenInfoPtr s = d.vnc.screen;
  s->screenData = &d;
  s->frameBuffer = reinterpret_cast<char*>(d.fb.data());
  s->desktopName = d.desktop_name.c_str();
  s->alwaysShared = TRUE;  // one shared session: a new viewer never kicks the others
  s->port = 0;             // LibVNCServer listens nowhere: viewers come through our fronts
  s->ipv6port = 0;
  s->autoPort = FALSE;
  s->httpPort = 0;
  s->httpDir = nullptr;
  s->deferUpdateTime =
      1;  // ms; latency first (damage is already coalesced per frame), but not 0: the output thread
          // polls with usleep(deferUpdateTime) during the handshake
  s->deferPtrUpdateTime =
      0;  // deliver every pointer event (the threaded loop never flushes deferred ones)
  s->backgroundLoop = TRUE;  // client threads; rfbStartOnHoldClient needs it
  s->newClientHook = Impl::OnNewClient;
  s->ptrAddEvent = Impl::OnPointer;
  s->kbdAddEvent = Impl::OnKey;
  s->setDesktopSizeHook = Impl::OnSetDesktopSize;
  s->permitFileTransfer = FALSE;
  {
    // 'x' = outline (foreground, black), '.' = fill (background, white); both opaque
    std::string shape(kArrowShape), mask(kArrowShape);
    for (char& c : shape) c = c == 'x' ? 'x' : ' ';
    for (char& c : mask) c = c == ' ' ? ' ' : 'x';
    d.vnc.cursor = rfbMakeXCursor(12, 19, shape.data(), mask.data());
    if (d.vnc.cursor) {
      d.vnc.cursor->xhot = d.vnc.cursor->yhot = 0;
      d.vnc.cursor->foreRed = d.vnc.cursor->foreGreen = d.vnc.cursor->foreBlue = 0;
      d.vnc.cursor->backRed = d.vnc.cursor->backGreen = d.vnc.cursor->backBlue = 0xffff;
      rfbSetCursor(s, d.vnc.cursor);
    }
  }
  if (!d.secrets.full.empty() || !d.secrets.view_only.empty()) {
    auto& list = d.vnc.password_list;
    list.reserve(3);
    if (!d.secrets.full.empty()) list.push_back(strdup(d.secrets.full.c_str()));
    s->authPasswdFirstViewOnly = static_cast<int>(list.size());
    if (!d.secrets.view_only.empty()) list.push_back(strdup(d.secrets.view_only.c_str()));
    list.push_back(nullptr);
    s->authPasswdData = list.data();
    s->passwordCheck = Impl::OnCheckPassword;
  }
  rfbInitServer(s);  // no listening sockets (port 0, no httpDir); sets up SIGPIPE handling

  // the fronts: the native port first, so that a web port taken shows that nothing leaks
  if (options.vnc_port >= 0) {
    d.native = std::make_unique<VncFront>(options.listen, options.vnc_port, limits, d, d.log,
                                          d.front_stats);
  }
  if (options.web_port >= 0) {
    WebFrontConfig config;
    config.root = options.web_root.empty() ? std::string(QSCOPE_NOVNC_DIR) : options.web_root;
    if (access((config.root + "/vnc.html").c_str(), R_OK) != 0) {
      throw std::runtime_error("noVNC not found: " + config.root + "/vnc.html (apt install novnc)");
    }
    config.policy.token = d.secrets.token;
    config.policy.listen = options.listen == "localhost" ? "127.0.0.1" : options.listen;
    config.policy.hostname = hostname;
    config.policy.allowed_hosts = options.allow_hosts;
    config.policy.allowed_origins = options.allow_origins;
    config.policy.max_viewers = options.max_viewers;
    config.limits = limits;
    config.tls = d.tls.get();
    config.view = [&d](const std::string& name) { return d.FetchView(name); };
    d.web = std::make_unique<WebFront>(std::move(config), options.listen, options.web_port, d,
                                       d.log, d.front_stats);
  }
}

RemoteDisplay::~RemoteDisplay() { Stop(); }

void RemoteDisplay::Stop() {
  Impl& d = *impl_;
  d.stop = true;
  d.Wake();
}

// ---- render loop --------------------------------------------------------------------------

void RemoteDisplay::Run() {
  Impl& d = *impl_;
  render::FrameDriverOptions fo;
  fo.width = d.options.width;
  fo.height = d.options.height;
  fo.min_font_px = render::kUiMinFontPx;
  render::FrameDriver driver(fo);
  // the window the viewer clicked goes out first, while the rest of its frame rasterises
  driver.SetEarlyPart([&d](const render::RgbaImage& image, render::PixelRect changed) {
    d.Publish(image, changed);
  });
  if (d.app.init) {
    ServeContext context;
    context.title_font = driver.title_font();
    context.wake = [&d, &driver] {
      driver.RequestFrames(3);
      d.Wake();
    };
    d.app.init(context);
  }
  // the app is shut down on this thread whatever happens, while the GL context still exists
  struct ShutdownGuard {
    const std::function<void()>& shutdown;
    ~ShutdownGuard() {
      if (shutdown) shutdown();
    }
  } shutdown_guard{d.app.shutdown};
  // whatever happens, no viewer may call into the driver after it is gone: stop the fronts,
  // close LibVNCServer's clients and wait for their threads before leaving
  struct ViewerGuard {
    Impl& d;
    ~ViewerGuard() {
      {
        std::lock_guard<std::mutex> lock(d.view_mutex);
        d.stop = true;
      }
      d.view_cv.notify_all();
      d.StopFronts();
      d.driver = nullptr;
      d.vnc.CloseAllAndWait(std::chrono::seconds(5));
    }
  } viewer_guard{d};
  const auto draw = d.app.draw;
  driver.Settle(draw, 3);
  d.Publish(driver.image(), render::PixelRect{0, 0, driver.width(), driver.height()});
  d.driver = &driver;
  ready_ = true;
  if (d.native) d.native->Start();
  if (d.web) d.web->Start();

  const auto min_interval = std::chrono::duration<double>(1.0 / std::max(1.0, d.options.max_fps));
  auto last_frame = Clock::now();
  while (!d.stop) {
    int rw = 0, rh = 0;
    {
      std::lock_guard<std::mutex> lock(d.resize_mutex);
      std::swap(rw, d.resize_w);
      std::swap(rh, d.resize_h);
    }
    if (rw > 0) driver.input().Push(InputEvent::Resize(rw, rh));
    d.Sweep();
    d.AnswerViewRequests();
    const bool busy = d.app.busy && d.app.busy();
    if (!driver.WantsFrame() && !busy) {
      // idle: sleep until a client callback wakes us (input, resize, stop); the timeout only
      // re-checks the app's busy() and the housekeeping now and then
      std::unique_lock<std::mutex> lock(d.wake_mutex);
      d.wake_cv.wait_for(lock, std::chrono::milliseconds(100),
                         [&] { return d.woken || d.stop.load(); });
      d.woken = false;
      continue;
    }
    // input is served at once; settling and background frames are paced to max_fps
    if (driver.input().Empty() && rw == 0) {
      const auto next = last_frame + std::chrono::duration_cast<Clock::duration>(min_interval);
      std::unique_lock<std::mutex> lock(d.wake_mutex);
      d.wake_cv.wait_until(lock, next, [&] { return d.woken || d.stop.load(); });
      d.woken = false;
      if (d.stop) break;
      if (Clock::now() < next && !driver.input().Empty()) {
        // input arrived while waiting: render now
      } else if (Clock::now() < next) {
        continue;
      }
    }
    last_frame = Clock::now();
    if (const long long pushed = d.button_pushed_ns.exchange(0)) {
      // how long the oldest waiting button change waited for this frame (the frame before
      // it, still running, or the pacing)
      const long long now_ns =
          std::chrono::duration_cast<std::chrono::nanoseconds>(last_frame.time_since_epoch())
              .count();
      d.input_wait_us += static_cast<long>((now_ns - pushed) / 1000);
      ++d.button_events;
    }
    driver.Frame(draw);
    const auto rendered = Clock::now();
    ++d.frames_rendered;
    if (driver.Capture()) d.Publish(driver.image(), driver.changed_rect());
    using std::chrono::duration_cast;
    using std::chrono::microseconds;
    d.render_us += duration_cast<microseconds>(rendered - last_frame).count();
    d.capture_us += duration_cast<microseconds>(Clock::now() - rendered).count();
  }
}

// ---- accessors ----------------------------------------------------------------------------

int RemoteDisplay::web_port() const { return impl_->web ? impl_->web->port() : -1; }
int RemoteDisplay::vnc_port() const { return impl_->native ? impl_->native->port() : -1; }
const std::string& RemoteDisplay::token() const { return impl_->secrets.token; }

std::string RemoteDisplay::Url() const {
  const Impl& d = *impl_;
  if (!d.web) return "";
  return std::string(d.tls ? "https" : "http") + "://" + d.host_for_url + ":" +
         std::to_string(d.web->port()) + "/" +
         (d.secrets.token.empty() ? "" : "?token=" + d.secrets.token);
}

std::string RemoteDisplay::VncAddress() const {
  const Impl& d = *impl_;
  if (!d.native) return "";
  return d.host_for_url + ":" + std::to_string(d.native->port());
}

RemoteDisplayStats RemoteDisplay::stats() const {
  const Impl& d = *impl_;
  RemoteDisplayStats s;
  s.frames_rendered = d.frames_rendered;
  s.updates_marked = d.updates_marked;
  s.rects_marked = d.rects_marked;
  s.pixels_marked = d.pixels_marked;
  s.clients_accepted = d.clients_accepted;
  {
    std::lock_guard<std::mutex> lock(impl_->vnc.mutex);
    s.clients_connected = d.vnc.clients;
  }
  {
    std::lock_guard<std::mutex> lock(d.viewers_mutex);
    s.viewers = d.viewers;
  }
  s.input_events = d.input_events;
  s.input_dropped_view_only = d.input_dropped;
  s.resizes = d.resizes;
  s.render_ms = d.render_us.load() / 1000.0;
  s.capture_ms = d.capture_us.load() / 1000.0;
  const FrontStats& f = d.front_stats;
  s.http_requests = f.http_requests;
  s.refused_host = f.refused_host;
  s.refused_token = f.refused_token;
  s.refused_origin = f.refused_origin;
  s.refused_full_page = f.refused_full_page;
  s.bad_requests = f.bad_requests;
  s.header_timeouts = f.header_timeouts;
  s.tls_failures = f.tls_failures;
  s.connections_dropped = d.web ? d.web->server().dropped_waiting() : 0;
  s.viewers_refused = f.viewers_refused;
  s.not_rfb = f.relay.not_rfb;
  s.websocket_errors = f.relay.websocket_errors;
  s.login_failures = d.login_failures;
  s.login_backoff_refusals = d.login_backoff_refusals;
  s.handshake_timeouts = d.handshake_timeouts;
  s.bytes_to_viewers = f.relay.bytes_to_viewers;
  s.bytes_from_viewers = f.relay.bytes_from_viewers;
  std::lock_guard<std::mutex> lock(d.fb_mutex);
  s.width = d.fb_width;
  s.height = d.fb_height;
  return s;
}

render::RgbaImage RemoteDisplay::Snapshot() const {
  const Impl& d = *impl_;
  std::lock_guard<std::mutex> lock(d.fb_mutex);
  render::RgbaImage img;
  img.width = d.fb_width;
  img.height = d.fb_height;
  img.pixels = d.fb;
  return img;
}

}  // namespace qscope::serve
