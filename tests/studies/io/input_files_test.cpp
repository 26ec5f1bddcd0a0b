// studies/io/input_files.hpp: RecordInputFile keeps files only while an InputFileLog lives,
// once per file (the same file through another spelling or a symbolic link too) with the
// first non-empty "named by", in the order first recorded; nested logs share the outermost.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "studies/io/input_files.hpp"
#include "tests/support/temporary_directory.hpp"

namespace studies_input_files_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;
namespace fs = std::filesystem;

TEST_CASE("RecordInputFile keeps nothing without a log", "[input_files]") {
  RecordInputFile("/nonexistent/params.toml", "x");
  CHECK(RecordedInputFiles().empty());
}

TEST_CASE("RecordInputFile keeps each file once with the first place that names it", "[input_files]") {
  const clutchopt::testing::TemporaryDirectory folder("input_files");
  std::ofstream(folder / "params.toml") << "a = 1\n";
  std::ofstream(folder / "fit.json") << "{}\n";
  fs::create_symlink(folder / "fit.json", folder / "link.json");
  {
    const InputFileLog log;
    RecordInputFile(folder / "params.toml");                                       // the command line
    RecordInputFile(folder / "fit.json", "params.toml:3: diaphragm_fit");
    RecordInputFile(folder / "sub" / ".." / "params.toml", "study.toml:2: parameters_file");  // same file, fills named_by
    RecordInputFile(folder / "link.json", "study.toml:9: design_from.summary");   // a link to fit.json
    RecordInputFile("");                                                          // ignored
    {
      const InputFileLog inner;  // nested: records into the outer log
      RecordInputFile(folder / "data.csv", "study.toml:5: fit[1].data");
    }
    const auto files = RecordedInputFiles();
    REQUIRE(files.size() == 3);
    CHECK(files[0].path == folder / "params.toml");
    CHECK(files[0].named_by == "study.toml:2: parameters_file");
    CHECK(files[1].path == folder / "fit.json");
    CHECK(files[1].named_by == "params.toml:3: diaphragm_fit");
    CHECK(files[2].path == folder / "data.csv");  // not yet existing: kept by its absolute path
  }
  CHECK(RecordedInputFiles().empty());  // forgotten with the outermost log
}

}  // namespace studies_input_files_test
