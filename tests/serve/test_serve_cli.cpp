// `qscope serve` as a process: flag validation, the loopback/TLS/password rules, clean shutdown
// on SIGINT/SIGTERM, log lines that do not multiply with attacks, and the robustness soak
// (connect/disconnect churn plus raw and WebSocket garbage senders while a steady viewer keeps
// clicking; the server's RSS must stay flat).
//
// The soak runs QSCOPE_SERVE_SOAK_SECONDS seconds (default 20; the full run is 60:
// `QSCOPE_SERVE_SOAK_SECONDS=60 ./qscope_serve_tests "[soak]"`).
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/run_command.h"
#include "support/temp_dir.h"
#include "vnc_test_client.h"
#include "ws_test_client.h"

namespace {

using qscope::serve::testing::TestConnection;
using qscope::serve::testing::VncTestClient;
using Clock = std::chrono::steady_clock;

// `qscope serve ...` in the background with its stdout+stderr read through a pipe.
class ServeProcess {
 public:
  explicit ServeProcess(const std::vector<std::string>& args) {
    int fds[2];
    REQUIRE(pipe(fds) == 0);
    pid_ = fork();
    REQUIRE(pid_ >= 0);
    if (pid_ == 0) {
      dup2(fds[1], 1);
      dup2(fds[1], 2);
      close(fds[0]);
      close(fds[1]);
      std::vector<char*> argv;
      argv.push_back(const_cast<char*>(QSCOPE_BINARY));
      argv.push_back(const_cast<char*>("serve"));
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(QSCOPE_BINARY, argv.data());
      _exit(127);
    }
    close(fds[1]);
    out_fd_ = fds[0];
    fcntl(out_fd_, F_SETFL, O_NONBLOCK);
  }
  ~ServeProcess() {
    if (pid_ > 0 && exit_code_ == -2) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (out_fd_ >= 0) close(out_fd_);
  }

  // Reads output until `pattern` matches (returns the match) or the timeout passes ("").
  std::string WaitFor(const std::regex& pattern, int timeout_ms, std::smatch* match = nullptr) {
    const auto end = Clock::now() + std::chrono::milliseconds(timeout_ms);
    while (Clock::now() < end) {
      Drain(50);
      std::smatch m;
      if (std::regex_search(output_, m, pattern)) {
        if (match) *match = m;
        return m.str();
      }
    }
    return "";
  }
  void Drain(int ms) {
    pollfd p{out_fd_, POLLIN, 0};
    if (poll(&p, 1, ms) > 0) {
      char buf[4096];
      ssize_t n;
      while ((n = read(out_fd_, buf, sizeof buf)) > 0) output_.append(buf, static_cast<size_t>(n));
    }
  }
  // Sends `sig` and waits (bounded) for the exit code; -1 if it did not exit normally.
  int Signal(int sig, int timeout_ms) {
    kill(pid_, sig);
    const auto end = Clock::now() + std::chrono::milliseconds(timeout_ms);
    while (Clock::now() < end) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        Drain(0);
        exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        return exit_code_;
      }
      Drain(20);
    }
    return -3;
  }
  long RssKb() const {
    std::ifstream in("/proc/" + std::to_string(pid_) + "/status");
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
    }
    return -1;
  }
  const std::string& output() const { return output_; }
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  int out_fd_ = -1;
  int exit_code_ = -2;
  std::string output_;
};

// The native VNC port a started server printed, or -1.
int StartedPort(ServeProcess& p) {
  std::smatch m;
  p.WaitFor(std::regex("VNC viewers connect to 127\\.0\\.0\\.1:([0-9]+)"), 60000, &m);
  return m.empty() ? -1 : std::stoi(m[1]);
}

// A raw TCP client: optionally does the RFB 3.8 handshake (no auth), then sends random bytes.
void GarbageClient(int port, uint32_t seed, bool handshake) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  timeval tv{2, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
  if (connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    close(fd);
    return;
  }
  auto read_n = [&](size_t n) {
    std::vector<char> b(n);
    size_t got = 0;
    while (got < n) {
      const ssize_t r = recv(fd, b.data() + got, n - got, 0);
      if (r <= 0) return false;
      got += static_cast<size_t>(r);
    }
    return true;
  };
  std::mt19937 rng(seed);
  if (handshake) {
    char version[12];
    if (recv(fd, version, 12, MSG_WAITALL) == 12) {
      send(fd, "RFB 003.008\n", 12, MSG_NOSIGNAL);
      unsigned char count = 0;
      if (recv(fd, &count, 1, MSG_WAITALL) == 1 && count > 0 && read_n(count)) {
        const unsigned char none = 1;
        send(fd, &none, 1, MSG_NOSIGNAL);
        if (read_n(4)) {
          const unsigned char shared = 1;
          send(fd, &shared, 1, MSG_NOSIGNAL);
          read_n(24);  // ServerInit header (the name follows; ignored)
        }
      }
    }
  }
  std::vector<unsigned char> junk(256 + rng() % 4096);
  for (auto& b : junk) b = static_cast<unsigned char>(rng());
  send(fd, junk.data(), junk.size(), MSG_NOSIGNAL);
  std::this_thread::sleep_for(std::chrono::milliseconds(rng() % 50));
  close(fd);
}

// A WebSocket client of the web front that sends random frames (and sometimes random bytes
// before the upgrade is even answered), then goes.
void WebSocketGarbageClient(int web_port, const std::string& token, uint32_t seed) {
  std::mt19937 rng(seed);
  TestConnection c;
  if (!c.Connect(web_port)) return;
  const std::string origin = "http://127.0.0.1:" + std::to_string(web_port);
  std::string bytes = qscope::serve::testing::UpgradeRequest(
      web_port, "/websockify?token=" + token, rng() % 8 == 0 ? "http://evil.example" : origin);
  const int frames = static_cast<int>(rng() % 6);
  for (int i = 0; i < frames; ++i) {
    std::string payload(rng() % 600, '\0');
    for (auto& b : payload) b = static_cast<char>(rng());
    if (rng() % 3 == 0) payload = "RFB 003.008\n" + payload;
    const uint8_t b0 = static_cast<uint8_t>(rng() % 4 == 0 ? rng() : 0x82);
    bytes += qscope::serve::testing::MaskedFrame(b0, payload, rng() % 8 != 0);
  }
  if (rng() % 2) {
    c.Send(bytes);  // all at once, before the 101
  } else {
    const size_t head = bytes.find("\r\n\r\n") + 4;
    c.Send(bytes.substr(0, head));
    c.ReadHead(2000);
    c.Send(bytes.substr(head));
  }
  c.ReadToEnd(static_cast<int>(rng() % 300));
}

// Lines of `output` that contain `text`.
int CountLines(const std::string& output, const std::string& text) {
  std::istringstream in(output);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) n += line.find(text) != std::string::npos;
  return n;
}

}  // namespace

TEST_CASE("serve cli: bad flags exit 2 with one line naming flag and value", "[serve][cli]") {
  struct Case {
    const char* args;
    const char* expect;
  };
  const Case cases[] = {
      {"serve --size 10x10", "--size 10x10"},
      {"serve --size big", "--size big"},
      {"serve --web-port 70000", "--web-port 70000"},
      {"serve --vnc-port 70000", "--vnc-port 70000"},
      {"serve --web-port -5", "--web-port -5"},
      {"serve --web-port -1", "--web-port -1"},  // and no --vnc-port: nothing to serve
      {"serve --vnc-port 6080", "--vnc-port 6080"},
      {"serve --port 5900", "--port 5900"},
      {"serve --listen not-an-address", "--listen not-an-address"},
      {"serve --listen 0.0.0.0", "--listen 0.0.0.0"},
      {"serve --listen 0.0.0.0 --web-port -1 --vnc-port 0", "--listen 0.0.0.0"},
      {"serve --password-file /nonexistent/pw", "--password-file /nonexistent/pw"},
      {"serve --password-file /dev/null", "--password-file /dev/null"},
      {"serve --token-file /dev/zero", "--token-file /dev/zero"},
      {"serve --no-token", "--no-token"},
      {"serve --tls-cert /nonexistent/cert.pem", "--tls-cert /nonexistent/cert.pem"},
      {"serve --tls-key /nonexistent/key.pem", "--tls-key /nonexistent/key.pem"},
      {"serve --allow-origin evil.example", "--allow-origin evil.example"},
      {"serve --max-viewers 0", "--max-viewers 0"},
      {"serve --max-fps 0", "--max-fps"},
      {"serve --run /nonexistent/run", "--run /nonexistent/run"},
  };
  for (const Case& c : cases) {
    INFO(c.args);
    const auto r = qscope::test::RunQscope(c.args);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find(c.expect) != std::string::npos);
    CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
  }
  // the non-loopback refusal points to the safe ways
  const auto r = qscope::test::RunQscope("serve --listen 0.0.0.0");
  CHECK(r.output.find("SSH tunnel") != std::string::npos);
  CHECK(r.output.find("--tls-cert") != std::string::npos);
  CHECK(r.output.find("--insecure") != std::string::npos);
}

TEST_CASE("serve cli: prints one working URL and stops cleanly on SIGTERM and SIGINT",
          "[serve][cli]") {
  for (int sig : {SIGTERM, SIGINT}) {
    ServeProcess p({"--demo", "--vnc-port", "0", "--web-port", "0", "--size", "640x400"});
    std::smatch m;
    p.WaitFor(std::regex("open (http://127\\.0\\.0\\.1:([0-9]+)/\\?token=([0-9a-f]{32}))\n"), 60000,
              &m);
    INFO(p.output());
    REQUIRE_FALSE(m.empty());
    CHECK(p.output().find("whoever has it can control the session") != std::string::npos);
    std::smatch v;
    p.WaitFor(std::regex("VNC viewers connect to 127\\.0\\.0\\.1:([0-9]+) \\(no password\\)"),
              10000, &v);
    REQUIRE_FALSE(v.empty());
    const int vnc_port = std::stoi(v[1]);
    VncTestClient c;
    REQUIRE(c.Connect(vnc_port));
    REQUIRE(c.PumpUntil([&] { return c.updates_received() > 0; }, 20000));
    CHECK(p.Signal(sig, 10000) == 0);
    CHECK(p.output().find("stopped") != std::string::npos);
    CHECK(c.Pump(500) == false);  // the server hung up
  }
}

TEST_CASE("serve cli: floods of bad logins and requests are logged once, not per attempt",
          "[serve][cli]") {
  qscope::test::TempDir dir;
  const std::string pw = dir.File("pw");
  std::ofstream(pw) << "s3cret\n";
  chmod(pw.c_str(), 0600);
  ServeProcess p(
      {"--demo", "--vnc-port", "0", "--web-port", "0", "--size", "320x200", "--password-file", pw});
  std::smatch m;
  p.WaitFor(std::regex("open http://127\\.0\\.0\\.1:([0-9]+)/\\?token="), 60000, &m);
  REQUIRE_FALSE(m.empty());
  const int web_port = std::stoi(m[1]);
  const int port = StartedPort(p);
  INFO(p.output());
  REQUIRE(port > 0);
  int attempts = 0;
  for (int i = 0; i < 20; ++i) {
    VncTestClient c;
    CHECK_FALSE(c.Connect(port, "guess" + std::to_string(i)));
    ++attempts;
  }
  for (int i = 0; i < 50; ++i) {
    TestConnection c;
    REQUIRE(c.Connect(web_port));
    c.Send(qscope::serve::testing::GetRequest(web_port, "/vnc.html"));
    c.ReadHead(5000);
  }
  p.Drain(500);
  const std::string& out = p.output();
  const int failures = CountLines(out, "wrong VNC password from 127.0.0.1");
  WARN(attempts << " bad logins gave " << failures << " failure lines and "
                << CountLines(out, "during its login back-off") << " back-off lines");
  // the back-off makes most attempts refusals; each failure is one line, refusals one in all
  CHECK(failures >= 1);
  CHECK(failures <= 5);
  CHECK(CountLines(out, "during its login back-off") == 1);
  CHECK(CountLines(out, "refused a request without the right token") == 1);
  CHECK(p.Signal(SIGTERM, 15000) == 0);
}

TEST_CASE(
    "serve cli: 8 churning clients and garbage senders do not disturb a steady viewer and RSS "
    "stays flat",
    "[serve][soak]") {
  const char* env = std::getenv("QSCOPE_SERVE_SOAK_SECONDS");
  const int seconds = env ? std::max(5, std::atoi(env)) : 20;
  ServeProcess p({"--demo", "--vnc-port", "0", "--web-port", "0", "--size", "640x400"});
  std::smatch url;
  p.WaitFor(std::regex("open http://127\\.0\\.0\\.1:([0-9]+)/\\?token=([0-9a-f]{32})"), 60000,
            &url);
  REQUIRE_FALSE(url.empty());
  const int web_port = std::stoi(url[1]);
  const std::string token = url[2];
  const int port = StartedPort(p);
  INFO(p.output());
  REQUIRE(port > 0);

  std::atomic<bool> stop{false};
  std::atomic<long> connects{0}, first_frames{0}, garbage{0}, ws_garbage{0};
  auto churn = [&](int id) {
    std::mt19937 rng(1000 + id);
    while (!stop) {
      VncTestClient c(id % 2 ? "tight zrle raw" : "zrle raw");
      if (c.Connect(port)) {
        ++connects;
        switch (rng() % 3) {
          case 0:
            break;  // gone right after the handshake, before any update
          case 1:   // gone in the middle of the first update
            c.Pump(static_cast<int>(rng() % 30));
            break;
          default:  // wait for a whole frame, wiggle the pointer, then go
            if (c.PumpUntil([&] { return c.updates_received() > 0; }, 5000)) ++first_frames;
            c.Pointer(static_cast<int>(rng() % 640), static_cast<int>(rng() % 400), 0);
            c.Pump(static_cast<int>(rng() % 100));
        }
      }
    }
  };
  auto junk = [&](int id) {
    uint32_t seed = 77 + id;
    while (!stop) {
      const uint32_t s = seed++;
      GarbageClient(port, s, s % 4 != 0);  // a quarter skip the handshake
      ++garbage;
    }
  };

  // the steady viewer: connected the whole time; clicks the button every ~second and must see
  // the click counter text change every time
  VncTestClient steady;
  REQUIRE(steady.Connect(port));
  REQUIRE(steady.PumpUntil([&] { return steady.updates_received() > 0; }, 20000));

  auto ws_junk = [&](int id) {
    uint32_t seed = 5000 + 1000 * id;
    while (!stop) {
      WebSocketGarbageClient(web_port, token, seed++);
      ++ws_garbage;
    }
  };

  std::vector<std::thread> threads;
  for (int i = 0; i < 8; ++i) threads.emplace_back(churn, i);
  for (int i = 0; i < 2; ++i) threads.emplace_back(junk, i);
  for (int i = 0; i < 2; ++i) threads.emplace_back(ws_junk, i);

  long rss_start = -1, rss_half = -1, rss_end = -1, rss_max = 0;
  std::ostringstream rss_series;
  int clicks_ok = 0, clicks_sent = 0, click_retries = 0;
  const auto t0 = Clock::now();
  while (Clock::now() - t0 < std::chrono::seconds(seconds)) {
    // The garbage senders are full-control clients (no password): their random bytes include
    // pointer events, and LibVNCServer gives the pointer to whichever client holds a button, so
    // a click can be ignored while a garbage client holds one (until it disconnects, < 60 ms).
    // A click is therefore retried up to 3 times; the picture must change every time.
    const std::vector<uint8_t> before = steady.Pixels();
    ++clicks_sent;
    for (int attempt = 0; attempt < 3; ++attempt) {
      if (attempt > 0) ++click_retries;
      REQUIRE(steady.Click(640 / 4, 400 * 3 / 10));
      if (steady.PumpUntil([&] { return steady.Pixels() != before; }, 3000)) {
        ++clicks_ok;
        break;
      }
    }
    steady.Pump(800);
    const long rss = p.RssKb();
    if (Clock::now() - t0 > std::chrono::seconds(seconds / 4) && rss_start < 0) rss_start = rss;
    if (Clock::now() - t0 > std::chrono::seconds(seconds / 2) && rss_half < 0) rss_half = rss;
    if (clicks_sent % 5 == 0) rss_series << " " << rss / 1024;
    rss_max = std::max(rss_max, rss);
    rss_end = rss;
  }
  stop = true;
  for (auto& t : threads) t.join();

  // a new viewer is still served after all that
  VncTestClient late;
  REQUIRE(late.Connect(port));
  REQUIRE(late.PumpUntil([&] { return late.updates_received() > 0; }, 20000));
  late.Close();

  WARN("soak " << seconds << " s: " << connects << " connections (" << first_frames
               << " waited for a frame), " << garbage << " raw and " << ws_garbage
               << " WebSocket garbage senders, steady viewer " << clicks_ok << "/" << clicks_sent
               << " clicks seen (" << click_retries << " retried); RSS " << rss_start
               << " kB after warm-up, " << rss_end << " kB at the end, max " << rss_max
               << " kB; MB every ~5 s:" << rss_series.str());
  CHECK(connects > 8 * seconds / 4);
  CHECK(garbage > seconds);
  CHECK(ws_garbage > seconds);
  CHECK(clicks_ok == clicks_sent);
  CHECK(rss_end - rss_start < 8 * 1024);  // flat: ~1,100 connections at ~13 kB each would be 14 MB
  CHECK(p.Signal(SIGTERM, 15000) == 0);
}
