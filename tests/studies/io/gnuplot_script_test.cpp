// studies/io/gnuplot_script.hpp: GnuplotQuote escapes what gnuplot's double-quoted strings
// and its command line would read otherwise (a quote, a backslash, a backquote, a line break
// and other control characters), checked by gnuplot itself reading the literals back, and
// GnuplotPngAndSvg writes the plot commands once per terminal.
#include "studies/io/gnuplot_script.hpp"

#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/support/temporary_directory.hpp"
#include "tests/support/text_file.hpp"

namespace studies_gnuplot_script_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using clutchopt::GnuplotPngAndSvg;
using clutchopt::GnuplotQuote;

TEST_CASE("GnuplotQuote escapes quotes and backslashes", "[gnuplot_script]") {
  CHECK(GnuplotQuote("surface.png") == "\"surface.png\"");
  CHECK(GnuplotQuote("a \"b\" c\\d") == "\"a \\\"b\\\" c\\\\d\"");
  CHECK(GnuplotQuote("") == "\"\"");
  CHECK(GnuplotQuote("it's") == "\"it's\"");  // a single quote needs nothing
}

TEST_CASE("GnuplotQuote writes backquotes, line breaks and control characters as escapes", "[gnuplot_script]") {
  CHECK(GnuplotQuote("a`touch x`b") == "\"a\\140touch x\\140b\"");
  CHECK(GnuplotQuote("first\nsecond") == "\"first\\nsecond\"");
  CHECK(GnuplotQuote("a\rb\tc") == "\"a\\rb\\tc\"");
  CHECK(GnuplotQuote(std::string("\x01\x1b\x7f", 3)) == "\"\\001\\033\\177\"");
  CHECK(GnuplotQuote("µ ±") == "\"µ ±\"");  // UTF-8 text stays as it is
}

// gnuplot reads each literal back (`print` into a file): the text it holds is the text given,
// and a backquoted command inside it is not run. The expected values are the inputs.
TEST_CASE("gnuplot reads every GnuplotQuote literal back as the text it was given, running nothing",
          "[gnuplot_script]") {
  const clutchopt::testing::TemporaryDirectory folder("gnuplot_quote");
  const std::filesystem::path ran = folder.path() / "ran";
  const std::vector<std::string> texts = {
      "plain title",
      "a`touch '" + ran.string() + "'`b",
      "`touch '" + ran.string() + "'`",
      "first line\nsecond line",
      "quote \" backslash \\ end\\",
      "tab\there, carriage\rreturn",
      "@macro %s %d $1 'single'",
      "µ ± °",
  };
  std::string script = "set print '" + (folder.path() / "printed.txt").string() + "'\n";
  for (const auto& text : texts) script += "print " + GnuplotQuote(text) + "\n";
  std::ofstream(folder.path() / "read_back.gp") << script;
  const std::string command = "cd '" + folder.path().string() + "' && gnuplot read_back.gp 2> gnuplot.err";
  const int status = std::system(command.c_str());
  INFO(clutchopt::testing::ReadTextFile(folder.path() / "gnuplot.err"));
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 0);
  std::string expected;
  for (const auto& text : texts) expected += text + "\n";
  CHECK(clutchopt::testing::ReadTextFile(folder.path() / "printed.txt") == expected);
  CHECK_FALSE(std::filesystem::exists(ran));
}

TEST_CASE("GnuplotPngAndSvg draws the commands into NAME.png and NAME.svg", "[gnuplot_script]") {
  const std::string script = GnuplotPngAndSvg("force", "plot x", 640, 480);
  CHECK(script ==
        "set terminal pngcairo size 640,480 enhanced font 'Sans,11'\n"
        "set output \"force.png\"\n"
        "plot x\n"
        "set output\n"
        "set terminal svg size 640,480 enhanced font 'Sans,11' background rgb 'white'\n"
        "set output \"force.svg\"\n"
        "plot x\n"
        "set output\n");
  CHECK(GnuplotPngAndSvg("a", "p").find("size 900,650") != std::string::npos);  // the default size
}

}  // namespace studies_gnuplot_script_test
