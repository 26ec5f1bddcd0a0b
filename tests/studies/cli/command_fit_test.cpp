// `clutchopt fit` end to end on garbage data: exit code 2 with one message, nothing written,
// an earlier result left intact; and the points used and dropped are said.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/temporary_directory.hpp"
#include "tests/support/text_file.hpp"

namespace fit_cli_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

namespace fs = std::filesystem;
using namespace clutchopt::testing;  // MakeTemporaryDirectory, ReadTextFile, WriteTextFile

namespace {

struct Run {
  int exit_code;  ///< -1 when the process did not exit normally (signal, crash)
  std::string err;
};

// A fresh folder per test (mkdtemp), so that ctest -j2 runs do not share files.
fs::path Scratch() { return MakeTemporaryDirectory("fit_cli"); }

Run RunFit(const fs::path& folder, const std::string& arguments) {
  const std::string command = "cd '" + folder.string() + "' && '" CLUTCHOPT_EXECUTABLE "' fit " + arguments + " > stdout.txt 2> stderr.txt";
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ReadTextFile(folder / "stderr.txt")};
}

// F = 100 lp + 3 lp² − 0.2 lp³ + a small deterministic wiggle, lp in mm, in the given row order.
std::string Csv(const std::vector<double>& travel_mm, const std::string& header = "travel_mm,force_N") {
  std::string text = header + "\n";
  int i = 0;
  for (double x : travel_mm) {
    const double force = 100.0 * x + 3.0 * x * x - 0.2 * x * x * x + 0.5 * ((i++ * 7) % 5 - 2);
    text += std::to_string(x) + "," + std::to_string(force) + "\n";
  }
  return text;
}

std::vector<double> Range(int count, double step) {
  std::vector<double> x;
  for (int i = 0; i < count; ++i) x.push_back(step * i);
  return x;
}

}  // namespace

TEST_CASE("fit cli: garbage cells exit 2 with file line and column and write nothing") {
  const fs::path folder = Scratch();
  struct Case {
    std::string name, text, message;
  };
  std::string hex = Csv(Range(12, 0.5));
  hex.replace(hex.find("\n1.000000,") + 1, 8, "0x10");
  std::string negative = Csv(Range(12, 0.5));
  negative.replace(negative.find("\n1.000000,") + 1, 8, "-1.00000");
  std::string huge = "travel_mm,force_N\n";
  for (int i = 0; i < 12; ++i) huge += std::to_string(0.5 * i) + "," + std::to_string(1 + i % 4) + "e300\n";
  std::string tiny = "travel_mm,force_N\n";
  for (int i = 0; i < 12; ++i) tiny += std::to_string(0.5 * i) + "," + std::to_string(1 + i % 4) + "e-310\n";
  const std::vector<Case> cases = {
      {"hex.csv", hex, "hex.csv:4: column 'travel_mm': '0x10' is not a number"},
      {"negative.csv", negative, "negative.csv:4: column 'travel_mm': travel -1.00000 is outside the allowed range 0..1000 mm"},
      {"huge.csv", huge, "huge.csv:2: column 'force_N': force 1e300 is outside the allowed range -1e+08..1e+08 N"},
      {"tiny.csv", tiny, "tiny.csv:2: force_N: the forces span only"},
  };
  for (const auto& c : cases) {
    SECTION(c.name) {
      WriteTextFile(folder / c.name, c.text);
      for (const char* model : {"poly", "exp-tanh"}) {
        const Run run = RunFit(folder, c.name + " --model " + model + " --out out");
        CHECK(run.exit_code == 2);
        CHECK_THAT(run.err, Catch::Contains(c.message));
        CHECK_FALSE(fs::exists(folder / "out"));
      }
    }
  }
  fs::remove_all(folder);
}

TEST_CASE("fit cli: a byte-order mark is skipped and a failed refit leaves the earlier result intact") {
  const fs::path folder = Scratch();
  WriteTextFile(folder / "bom.csv", "\xEF\xBB\xBF" + Csv(Range(30, 0.25)));
  const Run good = RunFit(folder, "bom.csv --out out");
  REQUIRE(good.exit_code == 0);
  const std::string before = ReadTextFile(folder / "out" / "summary.json");
  const auto summary = nlohmann::json::parse(before);
  CHECK(summary["status"] == "converged");
  CHECK(summary["inputs"]["points_fitted"] == 30);
  CHECK(summary["inputs"]["points_not_fitted"] == 0);
  // The same file with a hex cell: refused, and out/ is as it was.
  std::string bad = "\xEF\xBB\xBF" + Csv(Range(30, 0.25));
  bad.replace(bad.find("\n0.500000,") + 1, 8, "0x000001");
  WriteTextFile(folder / "bom.csv", bad);
  const Run refit = RunFit(folder, "bom.csv --out out");
  CHECK(refit.exit_code == 2);
  CHECK_THAT(refit.err, Catch::Contains("bom.csv:4:") && Catch::Contains("not a number"));
  CHECK(ReadTextFile(folder / "out" / "summary.json") == before);
  fs::remove_all(folder);
}

TEST_CASE("fit cli: unsorted rows refuse the default loading branch and --branch all fits every point") {
  const fs::path folder = Scratch();
  std::vector<double> travel = Range(40, 0.2);
  for (std::size_t i = 0; i + 1 < travel.size(); i += 3) std::swap(travel[i], travel[i + 1]);  // unsorted, no return stroke
  std::swap(travel[5], travel[39]);  // the largest travel early: before, 34 of 40 points were dropped
  WriteTextFile(folder / "unsorted.csv", Csv(travel));
  const Run loading = RunFit(folder, "unsorted.csv --out out");
  CHECK(loading.exit_code == 2);
  CHECK_THAT(loading.err, Catch::Contains("unsorted.csv:") && Catch::Contains("column 'travel_mm'") && Catch::Contains("--branch all") &&
                              Catch::Contains("--direction"));
  CHECK_FALSE(fs::exists(folder / "out"));
  const Run all = RunFit(folder, "unsorted.csv --branch all --out out");
  REQUIRE(all.exit_code == 0);
  const auto summary = nlohmann::json::parse(ReadTextFile(folder / "out" / "summary.json"));
  CHECK(summary["points"] == 40);
  CHECK(summary["inputs"]["points_fitted"] == 40);
  CHECK(summary["inputs"]["points_not_fitted"] == 0);
  fs::remove_all(folder);
}

TEST_CASE("fit cli: the summary and the notes say how many points of the other branch were not fitted") {
  const fs::path folder = Scratch();
  std::vector<double> travel = Range(25, 0.4);  // out to 9.6 mm ...
  for (int i = 23; i >= 0; i -= 2) travel.push_back(0.4 * i);  // ... and back, 12 rows
  WriteTextFile(folder / "stroke.csv", Csv(travel));
  const Run run = RunFit(folder, "stroke.csv --out out");
  REQUIRE(run.exit_code == 0);
  const auto summary = nlohmann::json::parse(ReadTextFile(folder / "out" / "summary.json"));
  CHECK(summary["inputs"]["points_in_file"] == 37);
  CHECK(summary["inputs"]["points_fitted"] == 25);
  CHECK(summary["inputs"]["points_not_fitted"] == 12);
  CHECK_THAT(run.err, Catch::Contains("fitted 25 of the 37 points (branch loading); the other 12"));
  fs::remove_all(folder);
}

// 2e5 points (a 1e6-point fit made a 134 MB SVG when every point was drawn): the plot draws
// every 40th row, 5000 points, and says so; points.csv keeps every row.
TEST_CASE("fit cli: a large fit draws a bounded number of points and keeps every point in points.csv") {
  const fs::path folder = Scratch();
  constexpr int kRows = 200000;
  std::string text = "travel_mm,force_N\n";
  text.reserve(kRows * 24);
  for (int i = 0; i < kRows; ++i) {
    const double x = 8.0 * i / (kRows - 1);
    text += std::to_string(x) + "," + std::to_string(100.0 * x + 3.0 * x * x - 0.2 * x * x * x + 0.5 * ((i * 7) % 5 - 2)) + "\n";
  }
  WriteTextFile(folder / "large.csv", text);
  const Run run = RunFit(folder, "large.csv --out out");
  REQUIRE(run.exit_code == 0);
  const auto summary = nlohmann::json::parse(ReadTextFile(folder / "out" / "summary.json"));
  CHECK(summary["inputs"]["points_fitted"] == kRows);
  CHECK(summary["plot"]["every"] == 40);
  CHECK(summary["plot"]["points_drawn"] == 5000);
  const std::string points = ReadTextFile(folder / "out" / "points.csv");
  CHECK(std::count(points.begin(), points.end(), '\n') == kRows + 1);  // the header and every row
  CHECK_THAT(ReadTextFile(folder / "out" / "fit.gp"), Catch::Contains("every 40") && Catch::Contains("5000 of 200000 points drawn"));
  // Drawn one by one the 2e5 points made a ~27 MB SVG; thinned, ~0.7 MB.
  CHECK(fs::file_size(folder / "out" / "fit.svg") < 3'000'000);
  CHECK(fs::file_size(folder / "out" / "fit.svg") > 10'000);
  fs::remove_all(folder);
}

TEST_CASE("fit cli: a flag outside the range of its [[fit]] key exits 2 with the range and writes nothing") {
  const fs::path folder = Scratch();
  WriteTextFile(folder / "data.csv", Csv(Range(12, 0.5)));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--degree 11", "--degree 11: allowed [1, 10]"},
      {"--model almen-laszlo --poissons-ratio 0.5", "--poissons-ratio 0.5: allowed (0, 0.5)"},
      {"--model almen-laszlo --inner-diameter 0.3", "--inner-diameter 0.3: must be less than --outer-diameter 0.2 m"},
  };
  for (const auto& [arguments, message] : cases) {
    INFO(arguments);
    const Run run = RunFit(folder, "data.csv " + arguments + " --out out");
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.err, Catch::Contains(message));
    CHECK_FALSE(fs::exists(folder / "out"));
  }
  fs::remove_all(folder);
}

}  // namespace fit_cli_test
