// studies/io/gnuplot_script.hpp: GnuplotQuote escapes a quote and a backslash (gnuplot's
// double-quoted strings), and GnuplotPngAndSvg writes the plot commands once per terminal.
#include <catch2/catch.hpp>

#include <string>

#include "studies/io/gnuplot_script.hpp"

namespace studies_gnuplot_script_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using clutchopt::GnuplotPngAndSvg;
using clutchopt::GnuplotQuote;

TEST_CASE("GnuplotQuote escapes quotes and backslashes", "[gnuplot_script]") {
  CHECK(GnuplotQuote("surface.png") == "\"surface.png\"");
  CHECK(GnuplotQuote("a \"b\" c\\d") == "\"a \\\"b\\\" c\\\\d\"");
  CHECK(GnuplotQuote("") == "\"\"");
  CHECK(GnuplotQuote("it's") == "\"it's\"");  // a single quote needs nothing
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
