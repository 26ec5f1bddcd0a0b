// Garbage in force-travel data is refused with one message naming file, line and column:
// non-decimal cells (hex, inf), a byte-order mark, travel or force outside its physical
// range, forces that do not vary, and rows whose order cannot give the branches.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "fit/fit.hpp"
#include "fit/force_travel_data.hpp"
#include "tests/support/force_travel_csv_error.hpp"

namespace fit_input_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt::fit;
using clutchopt::testing::ForceTravelCsvError;

namespace {

double ParsedTravel(const std::string& cell) {
  return ParseForceTravelCsv("travel_mm,force_N\n" + cell + ",1\n5,2\n", "t.csv", {}).travel_m.front();
}

// A loading curve F = 100 lp + 3 lp² (lp in mm) over `travel_mm`, in row order.
std::string Csv(const std::vector<double>& travel_mm) {
  std::string text = "travel_mm,force_N\n";
  for (double x : travel_mm) text += std::to_string(x) + "," + std::to_string(100.0 * x + 3.0 * x * x) + "\n";
  return text;
}

}  // namespace

TEST_CASE("fit input: cells are plain decimal numbers and the whole cell") {
  CHECK(ParsedTravel("1.5") == Approx(1.5e-3));
  CHECK(ParsedTravel("+1.5") == Approx(1.5e-3));
  CHECK(ParsedTravel(".5") == Approx(0.5e-3));
  CHECK(ParsedTravel("2.") == Approx(2e-3));
  CHECK(ParsedTravel("1.25E1") == Approx(12.5e-3));
  CHECK(ParsedTravel("25e-1") == Approx(2.5e-3));
  // 0x10 would be 16 to strtod; here it is not a number, in any column.
  const std::string hex = ForceTravelCsvError("travel_mm,force_N\n0,0\n0x10,5\n");
  CHECK_THAT(hex, Catch::Contains("test.csv:3:") && Catch::Contains("'travel_mm'") && Catch::Contains("'0x10' is not a number") &&
                      Catch::Contains("plain decimal"));
  CHECK_THAT(ForceTravelCsvError("travel_mm,force_N\n0,0\n1,0X1p4\n"), Catch::Contains("test.csv:3:") && Catch::Contains("'force_N'") &&
                                                               Catch::Contains("not a number"));
  for (const char* cell : {"1e", "e3", "--1", "1.2.3", "1_000", "1 000", "12mm", "."})
    CHECK_THAT(ForceTravelCsvError(std::string("travel_mm,force_N\n0,0\n1,") + cell + "\n"),
               Catch::Contains("test.csv:3:") && Catch::Contains("not a number"));
  CHECK_THAT(ForceTravelCsvError("travel_mm,force_N\n0,0\n1,infinity\n"), Catch::Contains("test.csv:3:") && Catch::Contains("not finite"));
  CHECK_THAT(ForceTravelCsvError("travel_mm,force_N\n0,0\n1,-NaN\n"), Catch::Contains("not finite"));
  CHECK_THAT(ForceTravelCsvError("travel_mm,force_N\n0,0\n1,1e400\n"), Catch::Contains("test.csv:3:") && Catch::Contains("range of double"));
}

TEST_CASE("fit input: a UTF-8 byte-order mark is skipped and odd bytes in names are shown") {
  const std::string text = "\xEF\xBB\xBFtravel_mm,force_N\n0,0\n1,10\n2,30\n";
  const ForceTravelData data = ParseForceTravelCsv(text, "bom.csv", {});
  REQUIRE(data.size() == 3);
  CHECK(data.travel_m[2] == Approx(2e-3));
  CHECK(data.line.front() == 2);
  // A name with a no-break space looks like 'travel_mm' but is not; the message says why.
  const std::string message = ForceTravelCsvError("travel\xC2\xA0mm,force_N\n0,0\n");
  CHECK_THAT(message, Catch::Contains("travel\\xC2\\xA0mm") && Catch::Contains("'travel_mm': no such column"));
}

TEST_CASE("fit input: travel and force outside their physical ranges are refused with the allowed range") {
  const std::string negative = ForceTravelCsvError("travel_mm,force_N\n0,0\n-0.5,3\n1,5\n");
  CHECK_THAT(negative, Catch::Contains("test.csv:3:") && Catch::Contains("'travel_mm'") && Catch::Contains("-0.5") &&
                           Catch::Contains("allowed range 0..1000 mm"));
  CHECK_THAT(ForceTravelCsvError("travel_m,force_N\n0,0\n-1e-9,3\n", {"travel_m", "force_N", "", ""}), Catch::Contains("allowed range 0..1 m"));
  CHECK_THAT(ForceTravelCsvError("travel_mm,force_N\n0,0\n1500,3\n"), Catch::Contains("test.csv:3:") && Catch::Contains("0..1000 mm"));
  CHECK_THAT(ForceTravelCsvError("travel_mm,force_N\n0,0\n1,1e300\n"),
             Catch::Contains("test.csv:3:") && Catch::Contains("'force_N'") && Catch::Contains("-1e+08..1e+08 N"));
  CHECK_THAT(ForceTravelCsvError("travel_mm,force_kN\n0,0\n1,-2e5\n", {"travel_mm", "force_kN", "", ""}), Catch::Contains("-100000..100000 kN"));
  CHECK_THAT(ForceTravelCsvError("travel_mm,force_N,w\n0,0,1\n1,1,1e300\n", {"travel_mm", "force_N", "", "w"}),
             Catch::Contains("test.csv:3:") && Catch::Contains("'w'") && Catch::Contains("(0, 1e+12]"));
}

TEST_CASE("fit input: forces near 1e-310 N or data built in code outside the ranges are refused by FitCurve") {
  std::string tiny = "travel_mm,force_N\n";
  for (int i = 0; i < 20; ++i) tiny += std::to_string(0.5 * i) + "," + std::to_string(i % 3 + 1) + "e-310\n";
  const ForceTravelData data = ParseForceTravelCsv(tiny, "tiny.csv", {});
  FitOptions options;
  for (const char* form : {"poly", "exp-tanh"}) {
    options.form.form = form;
    try {
      FitCurve(data, options);
      FAIL("expected a DataError");
    } catch (const DataError& error) {
      CHECK_THAT(std::string(error.what()), Catch::Contains("tiny.csv:2:") && Catch::Contains("force_N") &&
                                                Catch::Contains("span only") && Catch::Contains("at least 1e-06 N"));
    }
  }
  ForceTravelData huge = ParseForceTravelCsv(Csv({0, 1, 2, 3, 4, 5, 6, 7}), "huge.csv", {});
  for (double& f : huge.force_N) f *= 1e295;  // ~1e298 N: in code, past the CSV reader
  options.form.form = "poly";
  CHECK_THROWS_WITH(FitCurve(huge, options), Catch::Contains("huge.csv:3:") && Catch::Contains("-1e+08..1e+08 N"));
  ForceTravelData negative = ParseForceTravelCsv(Csv({0, 1, 2, 3, 4, 5, 6, 7}), "negative.csv", {});
  negative.travel_m[4] = -1e-3;
  CHECK_THROWS_WITH(FitCurve(negative, options), Catch::Contains("negative.csv:6:") && Catch::Contains("0..1 m"));
}

TEST_CASE("fit input: rows that are one stroke out and one back give the branches - any other order refuses a branch") {
  // Out and back, with jitter below 1 % of the range on the way out: split at the peak.
  const ForceTravelData stroke = ParseForceTravelCsv(Csv({0, 2, 4, 3.99, 6, 8, 10, 7, 5, 2, 0}), "s.csv", {});
  CHECK(stroke.branch_problem.empty());
  CHECK(SelectBranch(stroke, BranchSelection::kLoading).size() == 7);
  CHECK(SelectBranch(stroke, BranchSelection::kUnloading).size() == 4);
  // Unsorted rows without a return stroke (as NIST's Pontius file): before, the loading branch
  // silently kept the rows up to the largest travel (3 of 8); now it is refused, naming the row.
  const ForceTravelData unsorted = ParseForceTravelCsv(Csv({1, 4, 10, 2, 7, 3, 9, 5}), "u.csv", {});
  CHECK_FALSE(unsorted.branch_problem.empty());
  try {
    SelectBranch(unsorted, BranchSelection::kLoading);
    FAIL("expected a DataError");
  } catch (const DataError& error) {
    CHECK_THAT(std::string(error.what()), Catch::Contains("u.csv:6:") && Catch::Contains("'travel_mm'") &&
                                              Catch::Contains("rises above 2 mm at line 5") && Catch::Contains("--direction") &&
                                              Catch::Contains("--branch all") && Catch::Contains("sort the rows"));
  }
  CHECK_THROWS_WITH(SelectBranch(unsorted, BranchSelection::kUnloading), Catch::Contains("u.csv:6:"));
  CHECK(SelectBranch(unsorted, BranchSelection::kAll).size() == 8);
  // Falling before the peak by more than the tolerance is refused too.
  const ForceTravelData back_and_forth = ParseForceTravelCsv(Csv({0, 5, 4, 6, 10, 8}), "b.csv", {});
  CHECK_THAT(back_and_forth.branch_problem, Catch::Contains("b.csv:4:") && Catch::Contains("falls below 5 mm at line 3"));
  // A direction column gives the branches whatever the order.
  const ForceTravelData directed =
      ParseForceTravelCsv("travel_mm,force_N,d\n1,1,up\n4,4,up\n2,2,up\n9,9,down\n3,3,down\n", "d.csv", {"travel_mm", "force_N", "d", ""});
  CHECK(SelectBranch(directed, BranchSelection::kLoading).size() == 3);
}

}  // namespace fit_input_test
