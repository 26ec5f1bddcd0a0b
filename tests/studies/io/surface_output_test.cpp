// studies/io/surface_output.hpp: WriteSurface on a hand-made 2 x 2 surface into an
// OutputDirectory in a unique temporary folder (plots skipped: no gnuplot needed): the tidy
// CSV with unit columns and a blank line after each x block, the summary's minimum, maximum
// and sign change read off the four values, the script's ranges.
#include <catch2/catch.hpp>

#include <string>

#include "studies/io/json.hpp"
#include "studies/io/output_directory.hpp"
#include "studies/io/surface_output.hpp"
#include "studies/io/version.hpp"
#include "tests/support/temporary_directory.hpp"
#include "tests/support/text_file.hpp"

namespace studies_surface_output_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

TEST_CASE("WriteSurface writes the grid CSV summary and script", "[surface_output]") {
  SurfaceResult surface;
  surface.spec.name = "map";
  surface.spec.title = "aiding force";
  surface.spec.output = "aiding_force_N";
  surface.spec.x = SurfaceAxis{"spring.preload", 1000.0, 2000.0, 2, false};
  surface.spec.y = SurfaceAxis{"lever.l1_over_l2", 0.5, 1.0, 2, false};
  surface.x = {1000.0, 2000.0};
  surface.y = {0.5, 1.0};
  surface.values = {-1.0, 2.0, 3.0, 4.5};  // (x[i], y[j]) at i * 2 + j
  const testing::TemporaryDirectory folder("surface_output");
  OutputDirectory out(folder / "out");
  out.SkipPlots("test without gnuplot");
  const Json summary = WriteSurface(surface, ResolvedParameters{}, out, "map/");
  CHECK(clutchopt::testing::ReadTextFile(out.File("map/surface.csv")) ==
        "spring.preload_N,lever.l1_over_l2_1,aiding_force_N\n"
        "1000,0.5,-1\n1000,1,2\n\n"
        "2000,0.5,3\n2000,1,4.5\n\n");
  CHECK(summary["kind"] == "surface");
  CHECK(summary["clutchopt_version"] == kVersion);
  CHECK(summary["minimum"] == Json{{"spring.preload_N", 1000.0}, {"lever.l1_over_l2_1", 0.5}, {"aiding_force_N", -1.0}});
  CHECK(summary["maximum"] == Json{{"spring.preload_N", 2000.0}, {"lever.l1_over_l2_1", 1.0}, {"aiding_force_N", 4.5}});
  CHECK(summary["output_changes_sign"] == true);
  CHECK(summary["files"] == Json{"map/surface.csv", "map/surface.gp", "map/surface.png", "map/surface.svg"});
  CHECK(summary["x"]["column"] == "spring.preload_N");
  CHECK(Json::parse(clutchopt::testing::ReadTextFile(out.File("map/summary.json"))) == summary);
  const std::string script = clutchopt::testing::ReadTextFile(out.File("map/surface.gp"));
  CHECK(script.find("set xrange [1000:2000]\nset yrange [0.5:1]\n") != std::string::npos);
  CHECK(script.find("set output \"surface.png\"") != std::string::npos);
  CHECK(out.TakePlotNotes() == std::vector<std::string>{"map/surface.no-plot.txt"});
  // All values of one sign: no sign change.
  surface.values = {1.0, 2.0, 3.0, 4.0};
  CHECK(WriteSurface(surface, ResolvedParameters{}, out, "positive/")["output_changes_sign"] == false);
}

}  // namespace studies_surface_output_test
