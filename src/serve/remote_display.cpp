// Sections: logging | client callbacks (client threads) | accept loop | construction |
// render loop (render thread) | shutdown.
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
#include <stdexcept>

#include "render/frame_driver.h"
#include "render/input_queue.h"
#include "serve/keysym_text.h"
#include "serve/static_http.h"
#include "serve/tcp_listen.h"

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

}  // namespace

struct RemoteDisplay::Impl {
  ServeOptions options;
  ServeApp app;
  ServePasswords passwords;
  std::vector<char*> password_list;  // null-terminated, for rfbCheckPasswordByList
  std::string desktop_name = "qscope";
  std::string host_for_url;

  rfbScreenInfoPtr screen = nullptr;
  rfbCursorPtr cursor = nullptr;
  int listen_fd = -1;
  int wake_pipe[2] = {-1, -1};
  std::thread accept_thread;
  std::unique_ptr<StaticHttpServer> http;

  // framebuffer as served; the render thread writes it, client output threads read it
  std::vector<uint8_t> fb, retired_fb;
  int fb_width = 0, fb_height = 0;
  mutable std::mutex fb_mutex;  // guards fb contents for Snapshot() against the render thread

  std::atomic<render::FrameDriver*> driver{nullptr};
  std::atomic<bool> stop{false};
  std::mutex wake_mutex;
  std::condition_variable wake_cv;
  bool woken = false;

  std::mutex resize_mutex;
  int resize_w = 0, resize_h = 0;  // pending remote resize (0 = none)

  std::atomic<long> frames_rendered{0}, updates_marked{0}, clients_accepted{0}, input_events{0},
      input_dropped{0}, resizes{0}, render_us{0}, capture_us{0};
  std::atomic<int> clients_connected{0};
  std::mutex clients_mutex;
  std::condition_variable clients_cv;
  static constexpr int kMaxHandshakes = 16;  // connections being set up at once; more are closed
  std::mutex handshake_mutex;
  std::condition_variable handshake_cv;
  int handshakes = 0;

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
  }

  // ---- client callbacks: run on LibVNCServer's client threads -----------------------------
  struct ClientState {
    int buttons = 0;     // last RFB button mask
    int x = -1, y = -1;  // last pointer position pushed
    bool ctrl = false, alt = false, super = false;
    bool thread_started = false;  // rfbStartOnHoldClient ran: the client has its own input thread
  };

  static Impl* Of(rfbClientPtr cl) { return static_cast<Impl*>(cl->screen->screenData); }

  static enum rfbNewClientAction OnNewClient(rfbClientPtr cl) {
    Impl* self = Of(cl);
    cl->clientData = new ClientState;
    cl->clientGoneHook = OnClientGone;
    ++self->clients_accepted;
    const int now = ++self->clients_connected;
    VncLog("client %s connected (%d now)\n", cl->host ? cl->host : "?", now);
    if (now > self->options.max_clients || self->stop) return RFB_CLIENT_REFUSE;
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
      delete st;
      cl->clientData = nullptr;
      self->Wake();
    }
    {
      std::lock_guard<std::mutex> lock(self->clients_mutex);
      --self->clients_connected;
    }
    self->clients_cv.notify_all();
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
    if (x != st->x || y != st->y) {
      self->Push(InputEvent::MouseMove(static_cast<float>(x), static_cast<float>(y)));
      st->x = x;
      st->y = y;
    }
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

  // ---- accept loop: our own socket, so we choose the address family and learn the port -----
  void AcceptLoop() {
    while (!stop) {
      pollfd fds[2] = {{listen_fd, POLLIN, 0}, {wake_pipe[0], POLLIN, 0}};
      if (poll(fds, 2, -1) < 0) {
        if (errno == EINTR) continue;
        break;
      }
      if (stop || (fds[1].revents & POLLIN)) break;
      if (!(fds[0].revents & POLLIN)) continue;
      const int fd = accept4(listen_fd, nullptr, nullptr, SOCK_CLOEXEC);
      if (fd < 0) continue;
      const int one = 1;
      setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
      // rfbNewClient reads the first bytes (WebSocket handshake or nothing, with a timeout), so
      // it runs on its own short-lived thread: a slow or silent client never blocks accepting.
      // rfbStartOnHoldClient then starts the client's input/output threads.
      {
        std::lock_guard<std::mutex> lock(handshake_mutex);
        if (handshakes >= kMaxHandshakes) {
          close(fd);
          continue;
        }
        ++handshakes;
      }
      std::thread([this, fd] {
        rfbClientPtr cl = rfbNewClient(screen, fd);
        if (cl && !cl->onHold) {
          if (auto* st = static_cast<ClientState*>(cl->clientData)) st->thread_started = true;
          rfbStartOnHoldClient(cl);
        }
        std::lock_guard<std::mutex> lock(handshake_mutex);
        --handshakes;
        handshake_cv.notify_all();
      }).detach();
    }
    // handshakes still running use the screen: wait for them (each is bounded by its timeout)
    std::unique_lock<std::mutex> lock(handshake_mutex);
    handshake_cv.wait(lock, [&] { return handshakes == 0; });
  }

  void Bind(const std::string& address, int port) {
    listen_fd = ListenTcp(address, port, 32, "", "cannot listen for VNC");
  }

  // LibVNCServer gives the pointer to whichever client holds a button, before it checks
  // viewOnly: a view-only viewer holding a button down would lock everybody else's pointer out.
  // Called from the render loop (at least every 100 ms); the iterator keeps each client alive.
  void ReleaseViewOnlyPointerGrab() {
    rfbClientIteratorPtr it = rfbGetClientIterator(screen);
    while (rfbClientPtr cl = rfbClientIteratorNext(it)) {
      if (cl == screen->pointerClient && cl->viewOnly) {
        screen->pointerClient = nullptr;
        ++input_dropped;
      }
    }
    rfbReleaseClientIterator(it);
  }

  // ---- render thread ---------------------------------------------------------------------
  // Copies the changed rectangle of the capture into the served framebuffer and marks it.
  void Publish(const render::RgbaImage& image, render::PixelRect r) {
    if (image.width != fb_width || image.height != fb_height) {
      SwitchFramebuffer(image);
      return;
    }
    {
      std::lock_guard<std::mutex> lock(fb_mutex);
      const size_t row = static_cast<size_t>(fb_width) * 4;
      const size_t bytes = static_cast<size_t>(r.x1 - r.x0) * 4;
      for (int y = r.y0; y < r.y1; ++y) {
        std::memcpy(&fb[y * row + r.x0 * 4], image.At(r.x0, y), bytes);
      }
    }
    rfbMarkRectAsModified(screen, r.x0, r.y0, r.x1, r.y1);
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
      rfbNewFramebuffer(screen, reinterpret_cast<char*>(fb.data()), fb_width, fb_height, 8, 3, 4);
    }
    ++resizes;
    ++updates_marked;
  }
};

RemoteDisplay::RemoteDisplay(const ServeOptions& options, ServeApp app)
    : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  if (!app.draw) throw std::invalid_argument("RemoteDisplay: ServeApp::draw is empty");
  d.options = options;
  d.app = std::move(app);
  d.passwords = ValidateServeOptions(options, &warnings_);
  g_vnc_verbose = options.verbose;
  rfbLog = VncLog;
  rfbErr = VncLog;
  rfbMaxClientWait = 5000;  // ms a half-sent message may stall its client thread (default 20 s)

  d.Bind(options.listen, options.port);
  sockaddr_storage bound{};
  socklen_t len = sizeof bound;
  getsockname(d.listen_fd, reinterpret_cast<sockaddr*>(&bound), &len);
  port_ = bound.ss_family == AF_INET6 ? ntohs(reinterpret_cast<sockaddr_in6*>(&bound)->sin6_port)
                                      : ntohs(reinterpret_cast<sockaddr_in*>(&bound)->sin_port);
  if (pipe2(d.wake_pipe, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");

  // the framebuffer starts grey at the requested size; Run() replaces it with the first frame
  d.fb_width = options.width;
  d.fb_height = options.height;
  d.fb.assign(static_cast<size_t>(d.fb_width) * d.fb_height * 4, 128);
  int argc = 0;
  d.screen = rfbGetScreen(&argc, nullptr, d.fb_width, d.fb_height, 8, 3, 4);
  if (!d.screen) throw std::runtime_error("rfbGetScreen failed");
  rfbScreenInfoPtr s = d.screen;
  s->screenData = &d;
  s->frameBuffer = reinterpret_cast<char*>(d.fb.data());
  s->desktopName = d.desktop_name.c_str();
  s->alwaysShared = TRUE;  // one shared session: a new viewer never kicks the others
  s->port = 0;             // we listen ourselves (see AcceptLoop)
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
    d.cursor = rfbMakeXCursor(12, 19, shape.data(), mask.data());
    if (d.cursor) {
      d.cursor->xhot = d.cursor->yhot = 0;
      d.cursor->foreRed = d.cursor->foreGreen = d.cursor->foreBlue = 0;
      d.cursor->backRed = d.cursor->backGreen = d.cursor->backBlue = 0xffff;
      rfbSetCursor(s, d.cursor);
    }
  }
  if (!d.passwords.full.empty() || !d.passwords.view_only.empty()) {
    if (!d.passwords.full.empty()) d.password_list.push_back(strdup(d.passwords.full.c_str()));
    s->authPasswdFirstViewOnly = static_cast<int>(d.password_list.size());
    if (!d.passwords.view_only.empty())
      d.password_list.push_back(strdup(d.passwords.view_only.c_str()));
    d.password_list.push_back(nullptr);
    s->authPasswdData = d.password_list.data();
    s->passwordCheck = rfbCheckPasswordByList;
  }
  rfbInitServer(s);  // no listening sockets (port 0, no httpDir); sets up SIGPIPE handling

  std::string host = options.listen == "localhost" ? "127.0.0.1" : options.listen;
  if (host == "0.0.0.0" || host == "::") {
    char name[256] = {};
    gethostname(name, sizeof name - 1);
    host = name;
  }
  d.host_for_url = host.find(':') != std::string::npos ? "[" + host + "]" : host;
  if (options.web_port >= 0) {
    const std::string root =
        options.web_root.empty() ? std::string(QSCOPE_NOVNC_DIR) : options.web_root;
    if (access((root + "/vnc.html").c_str(), R_OK) != 0) {
      throw std::runtime_error("noVNC not found: " + root + "/vnc.html (apt install novnc)");
    }
    d.http = std::make_unique<StaticHttpServer>(root, options.listen, options.web_port);
    d.http->set_redirect_root(Url());
  }
}

RemoteDisplay::~RemoteDisplay() {
  Impl& d = *impl_;
  Stop();
  if (d.accept_thread.joinable()) d.accept_thread.join();
  d.http.reset();
  if (d.screen) {
    rfbClientIteratorPtr it = rfbGetClientIterator(d.screen);
    while (rfbClientPtr cl = rfbClientIteratorNext(it)) rfbCloseClient(cl);
    rfbReleaseClientIterator(it);
    bool all_gone;
    {
      std::unique_lock<std::mutex> lock(d.clients_mutex);
      all_gone = d.clients_cv.wait_for(lock, std::chrono::seconds(5),
                                       [&] { return d.clients_connected.load() == 0; });
    }
    // a client thread that did not finish still points into the screen: leak rather than crash
    if (all_gone) {
      d.screen->cursor = nullptr;
      rfbScreenCleanup(d.screen);
      if (d.cursor) rfbFreeCursor(d.cursor);
      for (char* p : d.password_list) free(p);
    }
  }
  if (d.listen_fd >= 0) close(d.listen_fd);
  for (int fd : d.wake_pipe) {
    if (fd >= 0) close(fd);
  }
}

void RemoteDisplay::Stop() {
  Impl& d = *impl_;
  d.stop = true;
  if (d.wake_pipe[1] >= 0) (void)!write(d.wake_pipe[1], "x", 1);
  d.Wake();
}

void RemoteDisplay::Run() {
  Impl& d = *impl_;
  render::FrameDriverOptions fo;
  fo.width = d.options.width;
  fo.height = d.options.height;
  render::FrameDriver driver(fo);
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
  const auto draw = d.app.draw;
  driver.Settle(draw, 3);
  d.Publish(driver.image(), render::PixelRect{0, 0, driver.width(), driver.height()});
  d.driver = &driver;
  ready_ = true;
  d.accept_thread = std::thread([&d] { d.AcceptLoop(); });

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
    if (!d.password_list.empty()) d.ReleaseViewOnlyPointerGrab();
    const bool busy = d.app.busy && d.app.busy();
    if (!driver.WantsFrame() && !busy) {
      // idle: sleep until a client callback wakes us (input, resize, stop); the timeout only
      // re-checks the app's busy() now and then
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
    driver.Frame(draw);
    const auto rendered = Clock::now();
    ++d.frames_rendered;
    if (driver.Capture()) d.Publish(driver.image(), driver.changed_rect());
    using std::chrono::duration_cast;
    using std::chrono::microseconds;
    d.render_us += duration_cast<microseconds>(rendered - last_frame).count();
    d.capture_us += duration_cast<microseconds>(Clock::now() - rendered).count();
  }
  // stop taking input before the driver goes away
  d.stop = true;
  if (d.wake_pipe[1] >= 0) (void)!write(d.wake_pipe[1], "x", 1);
  if (d.accept_thread.joinable()) d.accept_thread.join();
  d.driver = nullptr;
  // client threads may still be inside a callback that loaded the pointer: close them first
  rfbClientIteratorPtr it = rfbGetClientIterator(d.screen);
  while (rfbClientPtr cl = rfbClientIteratorNext(it)) rfbCloseClient(cl);
  rfbReleaseClientIterator(it);
  std::unique_lock<std::mutex> lock(d.clients_mutex);
  d.clients_cv.wait_for(lock, std::chrono::seconds(5),
                        [&] { return d.clients_connected.load() == 0; });
}

int RemoteDisplay::web_port() const { return impl_->http ? impl_->http->port() : -1; }

std::string RemoteDisplay::Url() const {
  const Impl& d = *impl_;
  if (!d.http) return "";
  return "http://" + d.host_for_url + ":" + std::to_string(d.http->port()) +
         "/vnc.html?host=" + d.host_for_url + "&port=" + std::to_string(port_) +
         "&autoconnect=1&resize=remote&reconnect=1";
}

std::string RemoteDisplay::VncAddress() const {
  return impl_->host_for_url + ":" + std::to_string(port_);
}

RemoteDisplayStats RemoteDisplay::stats() const {
  const Impl& d = *impl_;
  RemoteDisplayStats s;
  s.frames_rendered = d.frames_rendered;
  s.updates_marked = d.updates_marked;
  s.clients_accepted = d.clients_accepted;
  s.clients_connected = d.clients_connected;
  s.input_events = d.input_events;
  s.input_dropped_view_only = d.input_dropped;
  s.resizes = d.resizes;
  s.render_ms = d.render_us.load() / 1000.0;
  s.capture_ms = d.capture_us.load() / 1000.0;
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
