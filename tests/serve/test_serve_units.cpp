// Pure pieces of the remote display: option validation, keysym text.
#include <rfb/keysym.h>
#include <sys/stat.h>

#include <catch2/catch.hpp>
#include <fstream>

#include "serve/keysym_text.h"
#include "serve/serve_options.h"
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

TEST_CASE("serve: the loopback and password rules", "[serve]") {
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
  CHECK(ValidateServeOptions(o, &warnings).full.empty());
  CHECK(warnings.empty());

  o.listen = "0.0.0.0";
  CHECK_THROWS_WITH(ValidateServeOptions(o, nullptr), Catch::Contains("--listen 0.0.0.0"));
  o.insecure = true;
  warnings.clear();
  CHECK_NOTHROW(ValidateServeOptions(o, &warnings));
  CHECK(warnings.find("--insecure") != std::string::npos);

  o.insecure = false;
  o.password_file = pw;
  o.view_only_password_file = view;
  warnings.clear();
  const ServePasswords p = ValidateServeOptions(o, &warnings);
  CHECK(p.full == "longpassword");
  CHECK(p.view_only == "viewonly");
  CHECK(warnings.find("first 8 characters") != std::string::npos);
  CHECK(warnings.find("readable by other users") != std::string::npos);  // view is 0644
  CHECK(warnings.find("SSH tunnel") != std::string::npos);

  o.view_only_password_file = same;
  CHECK_THROWS_WITH(ValidateServeOptions(o, nullptr), Catch::Contains("--view-only-password-file"));
  o.view_only_password_file = empty;
  CHECK_THROWS_WITH(ValidateServeOptions(o, nullptr), Catch::Contains("empty"));
  o.view_only_password_file = "";
  o.port = 6080;
  o.web_port = 6080;
  CHECK_THROWS_WITH(ValidateServeOptions(o, nullptr), Catch::Contains("--web-port 6080"));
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
