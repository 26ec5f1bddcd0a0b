// studies/engine/progress.hpp: the progress line written to a stream that is not a terminal
// (a temporary file): Update within 5 s of the start prints nothing, Finish prints one plain
// line with the cases done (with those recorded before a resume), failed, rate and time.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <string>

#include "studies/engine/progress.hpp"
#include "tests/support/temporary_directory.hpp"
#include "tests/support/text_file.hpp"

namespace studies_progress_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

TEST_CASE("Progress writes one plain last line to a stream that is not a terminal", "[progress]") {
  const clutchopt::testing::TemporaryDirectory folder("progress");
  const auto path = folder / "log.txt";
  std::FILE* stream = std::fopen(path.c_str(), "w");
  REQUIRE(stream != nullptr);
  {
    clutchopt::engine::Progress progress("doe[1] grid", 20, 5, stream);
    progress.Update(3, 1);  // less than 5 s after the start: no line on a log
    CHECK(clutchopt::testing::ReadTextFile(path).empty());
    progress.Finish(15, 2);
  }
  std::fclose(stream);
  const std::string text = clutchopt::testing::ReadTextFile(path);
  INFO(text);
  // "  LABEL: DONE/TOTAL cases, F failed, R cases/s, T s elapsed\n", no carriage return.
  CHECK(text.starts_with("  doe[1] grid: 20/20 cases, 2 failed, "));
  CHECK(text.find(" cases/s, ") != std::string::npos);
  CHECK(text.ends_with(" s elapsed\n"));
  CHECK(text.find('\r') == std::string::npos);
  CHECK(std::count(text.begin(), text.end(), '\n') == 1);
}

}  // namespace studies_progress_test
