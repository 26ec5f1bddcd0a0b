// studies/io/status_lines.hpp: StatusLine prints (formatted, flushed) while status lines are
// on and nothing while they are off; StatusLinesScope sets them for its lifetime and then
// restores what they were, nested scopes included. Warning ends an open status line first. stderr is captured in a file
// (dup2).
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "studies/io/status_lines.hpp"
#include "tests/support/temporary_directory.hpp"

namespace studies_status_lines_test {  // each test file in its own namespace: unity batches

namespace {

// What `print` writes to stderr (file descriptor 2), read back from a file.
template <typename Print>
std::string CapturedStderr(Print print) {
  const clutchopt::testing::TemporaryDirectory folder("status_lines");
  const std::string file = (folder / "stderr.txt").string();
  std::fflush(stderr);
  const int saved = ::dup(2);
  REQUIRE(saved >= 0);
  std::FILE* capture = std::fopen(file.c_str(), "w");
  REQUIRE(capture != nullptr);
  ::dup2(::fileno(capture), 2);
  print();
  std::fflush(stderr);
  ::dup2(saved, 2);
  ::close(saved);
  std::fclose(capture);
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

TEST_CASE("StatusLine prints while status lines are on and nothing while they are off", "[status_lines]") {
  REQUIRE(clutchopt::StatusLinesOn());  // the default
  CHECK(CapturedStderr([] { clutchopt::StatusLine("[%d/%zu] %s ...", 1, std::size_t{2}, "doe"); }) == "[1/2] doe ...");
  {
    const clutchopt::StatusLinesScope off(false);
    CHECK_FALSE(clutchopt::StatusLinesOn());
    CHECK(CapturedStderr([] { clutchopt::StatusLine("[%d/%d] doe\n", 1, 2); }).empty());
    {
      const clutchopt::StatusLinesScope on(true);
      CHECK(clutchopt::StatusLinesOn());
      CHECK(CapturedStderr([] { clutchopt::StatusLine(" %s", "slsqp"); }) == " slsqp");
    }
    CHECK_FALSE(clutchopt::StatusLinesOn());  // the inner scope restored "off"
  }
  CHECK(clutchopt::StatusLinesOn());
}

TEST_CASE("Warning starts its own line after an open status line and prints with status lines off", "[status_lines]") {
  CHECK(CapturedStderr([] {
          clutchopt::StatusLine("[%d/%d] quasi_static far ...", 4, 18);
          clutchopt::Warning("%s: %s", "far", "outside");
          clutchopt::StatusLine(" done\n");
        }) == "[4/18] quasi_static far ...\nclutchopt: warning: far: outside\n done\n");
  CHECK(CapturedStderr([] {
          clutchopt::StatusLine("[1/2] doe\n");  // a closed line: no empty line before the warning
          clutchopt::Warning("w%d", 1);
        }) == "[1/2] doe\nclutchopt: warning: w1\n");
  const clutchopt::StatusLinesScope off(false);
  CHECK(CapturedStderr([] { clutchopt::Warning("quiet %s", "run"); }) == "clutchopt: warning: quiet run\n");
}

}  // namespace studies_status_lines_test
