// Pure pieces of the remote display: option validation, keysym text.
#include <rfb/keysym.h>
#include <sys/stat.h>

#include <catch2/catch.hpp>
#include <fstream>

#include "serve/keysym_text.h"
#include "serve/serve_options.h"
#include "serve/web_policy.h"
#include "support/temp_dir.h"

namespace qscope::serve {

TEST_CASE("serve: loopback addresses", "[serve]") {
  CHECK(IsLoopbackAddress("127.0.0.1"));
  CHECK(IsLoopbackAddress("127.1.2.3"));
  CHECK(IsLoopbackAddress("::1"));
  CHECK(IsLoopbackAddress("localhost"));
  CHECK_FALSE(IsLoopbackAddress("0.0.0.0"));
  CHECK_FALSE(IsLoopbackAddress("::"));
  CHECK_FALSE(IsLoopbackAddress("192.168.1.5"));
  CHECK_FALSE(IsLoopbackAddress("128.0.0.1"));
}

TEST_CASE("serve: size parsing", "[serve]") {
  int w = 0, h = 0;
  ParseSize("--size", "1600x1000", &w, &h);
  CHECK((w == 1600 && h == 1000));
  CHECK_THROWS_WITH(ParseSize("--size", "1600", &w, &h), Catch::Contains("--size 1600"));
  CHECK_THROWS_AS(ParseSize("--size", "10x10", &w, &h), ServeOptionError);
  CHECK_THROWS_AS(ParseSize("--size", "9000x100", &w, &h), ServeOptionError);
}

TEST_CASE("serve: the loopback, TLS, token and password rules", "[serve]") {
  test::TempDir dir;
  const std::string pw = dir.File("pw"), view = dir.File("view"), same = dir.File("same"),
                    empty = dir.File("empty");
  std::ofstream(pw) << "longpassword\n";
  std::ofstream(view) << "viewonly\r\n";
  std::ofstream(same) << "longpass-but-same-prefix\n";
  std::ofstream(empty) << "\n";
  chmod(pw.c_str(), 0600);
  chmod(view.c_str(), 0644);
  ServeOptions o;
  std::string warnings;
  const ServeSecrets defaults = ValidateServeOptions(o, &warnings);
  CHECK(defaults.full.empty());
  CHECK(defaults.token.size() == 32);  // a token by default
  CHECK(ValidateServeOptions(o, nullptr).token != defaults.token);
  CHECK(warnings.empty());

  // beyond loopback the web front needs TLS (or --insecure), the native port a password
  o.listen = "0.0.0.0";
  CHECK_THROWS_WITH(ValidateServeOptions(o, nullptr),
                    Catch::Contains("--listen 0.0.0.0") && Catch::Contains("without TLS"));
  o.insecure = true;
  warnings.clear();
  CHECK_NOTHROW(ValidateServeOptions(o, &warnings));
  CHECK(warnings.find("--insecure") != std::string::npos);
  o.insecure = false;
  o.web_port = -1;
  o.vnc_port = 5900;
  CHECK_THROWS_WITH(ValidateServeOptions(o, nullptr), Catch::Contains("--password-file"));

  o.password_file = pw;
  o.view_only_password_file = view;
  warnings.clear();
  const ServeSecrets p = ValidateServeOptions(o, &warnings);
  CHECK(p.full == "longpassword");
  CHECK(p.view_only == "viewonly");
  CHECK(p.token.empty());  // no web front, no token
  CHECK(warnings.find("first 8 characters") != std::string::npos);
  CHECK(warnings.find("readable by other users") != std::string::npos);  // view is 0644
  CHECK(warnings.find("SSH tunnel") != std::string::npos);

  o.view_only_password_file = same;
  CHECK_THROWS_WITH(ValidateServeOptions(o, nullptr), Catch::Contains("--view-only-password-file"));
  o.view_only_password_file = empty;
  CHECK_THROWS_WITH(ValidateServeOptions(o, nullptr), Catch::Contains("empty"));
  o.view_only_password_file = "";
  o.listen = "127.0.0.1";
  o.vnc_port = 6080;
  o.web_port = 6080;
  CHECK_THROWS_WITH(ValidateServeOptions(o, nullptr), Catch::Contains("--vnc-port 6080"));
  o.vnc_port = -1;
  o.web_port = -1;
  CHECK_THROWS_WITH(ValidateServeOptions(o, nullptr), Catch::Contains("nothing left to serve"));

  ServeOptions t;
  t.no_token = true;
  CHECK_THROWS_WITH(ValidateServeOptions(t, nullptr), Catch::Contains("--no-token"));
  t.insecure = true;
  warnings.clear();
  CHECK(ValidateServeOptions(t, &warnings).token.empty());
  CHECK(warnings.find("can watch and control") != std::string::npos);
  t = ServeOptions{};
  t.tls_cert = pw;
  CHECK_THROWS_WITH(ValidateServeOptions(t, nullptr), Catch::Contains("needs --tls-key"));
  t.tls_cert = "";
  t.tls_key = pw;
  CHECK_THROWS_WITH(ValidateServeOptions(t, nullptr), Catch::Contains("needs --tls-cert"));
  t = ServeOptions{};
  t.allow_origins = {"http://127.0.0.1:8000", "evil"};
  CHECK_THROWS_WITH(ValidateServeOptions(t, nullptr), Catch::Contains("--allow-origin evil"));
  t = ServeOptions{};
  t.max_viewers = 0;
  CHECK_THROWS_WITH(ValidateServeOptions(t, nullptr), Catch::Contains("--max-viewers 0"));
}

TEST_CASE("serve: secret files must be small regular files", "[serve]") {
  test::TempDir dir;
  const std::string fifo = dir.File("fifo"), big = dir.File("big"), token = dir.File("token"),
                    short_token = dir.File("short"), bad_token = dir.File("bad");
  REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);
  std::ofstream(big) << std::string(10000, 'x') << "\n";
  std::ofstream(token) << "0123456789abcdef-token\n";
  std::ofstream(short_token) << "short\n";
  std::ofstream(bad_token) << "has spaces in the token\n";
  // a FIFO, a device or a directory is refused without blocking or reading for ever
  CHECK_THROWS_WITH(ReadPasswordFile("--password-file", fifo),
                    Catch::Contains("not a regular file"));
  CHECK_THROWS_WITH(ReadPasswordFile("--password-file", "/dev/zero"),
                    Catch::Contains("not a regular file"));
  CHECK_THROWS_WITH(ReadPasswordFile("--password-file", dir.path()),
                    Catch::Contains("not a regular file"));
  CHECK_THROWS_WITH(ReadPasswordFile("--password-file", big), Catch::Contains("larger than"));
  CHECK(ReadTokenFile("--token-file", token) == "0123456789abcdef-token");
  CHECK_THROWS_WITH(ReadTokenFile("--token-file", short_token), Catch::Contains("16..256"));
  CHECK_THROWS_WITH(ReadTokenFile("--token-file", bad_token), Catch::Contains("only A-Z"));
  ServeOptions o;
  o.token_file = token;
  chmod(token.c_str(), 0600);
  CHECK(ValidateServeOptions(o, nullptr).token == "0123456789abcdef-token");
}

TEST_CASE("serve: keysyms as typed text", "[serve]") {
  CHECK(TextFromKeysym(XK_a) == 'a');
  CHECK(TextFromKeysym(XK_A) == 'A');
  CHECK(TextFromKeysym(XK_space) == ' ');
  CHECK(TextFromKeysym(XK_udiaeresis) == 0xfc);
  CHECK(TextFromKeysym(0x01000000 + 0x03b8) == 0x03b8);  // Unicode keysym: theta
  CHECK(TextFromKeysym(XK_KP_5) == '5');
  CHECK(TextFromKeysym(XK_KP_Decimal) == '.');
  CHECK(TextFromKeysym(XK_Return) == 0);
  CHECK(TextFromKeysym(XK_Left) == 0);
  CHECK(TextFromKeysym(XK_Shift_L) == 0);
  CHECK(TextFromKeysym(XK_F1) == 0);
}

}  // namespace qscope::serve
