// CSV loading of force-travel data: units from column suffixes, comments, branches,
// weights, and one clear message (file, line, column) for every kind of bad input.
#include <catch2/catch.hpp>

#include <string>

#include "fit/fit.hpp"
#include "fit/force_travel_data.hpp"
#include "tests/support/force_travel_csv_error.hpp"

namespace fit_data_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt::fit;
using clutchopt::testing::ForceTravelCsvError;

TEST_CASE("fit data: units come from the column suffix and are converted to SI") {
  const std::string text = "# a comment line\n# another\ntravel_mm,force_kN,travel_m,force_N\n1.5,2.0,0.0015,2000\n3.0,4.5,0.003,4500\n";
  const auto mm = ParseForceTravelCsv(text, "t.csv", {"travel_mm", "force_kN", "", ""});
  const auto m = ParseForceTravelCsv(text, "t.csv", {"travel_m", "force_N", "", ""});
  REQUIRE(mm.size() == 2);
  for (std::size_t i = 0; i < 2; ++i) {
    CHECK(mm.travel_m[i] == Approx(m.travel_m[i]).epsilon(1e-15));
    CHECK(mm.force_N[i] == Approx(m.force_N[i]).epsilon(1e-15));
  }
  CHECK(mm.travel_m[1] == Approx(3.0e-3));
  CHECK(mm.force_N[1] == Approx(4500.0));
  CHECK(mm.line[0] == 4);  // comments and header counted
  CHECK(mm.weight[0] == 1.0);
}

TEST_CASE("fit data: branches from a direction column or split at the largest travel") {
  const std::string text = "travel_mm,force_N,dir\n0,0,up\n1,10,load\n2,20,+1\n1.5,12,down\n0.5,3,unloading\n";
  const auto with_column = ParseForceTravelCsv(text, "t.csv", {"travel_mm", "force_N", "dir", ""});
  const auto automatic = ParseForceTravelCsv(text, "t.csv", {"travel_mm", "force_N", "", ""});
  const std::vector<Branch> expected = {Branch::kLoading, Branch::kLoading, Branch::kLoading, Branch::kUnloading, Branch::kUnloading};
  CHECK(with_column.branch == expected);
  CHECK(automatic.branch == expected);
  CHECK(SelectBranch(automatic, BranchSelection::kLoading).size() == 3);
  CHECK(SelectBranch(automatic, BranchSelection::kUnloading).size() == 2);
  CHECK(SelectBranch(automatic, BranchSelection::kAll).size() == 5);
  CHECK(SelectBranch(automatic, BranchSelection::kUnloading).line == std::vector<long>{5, 6});
}

TEST_CASE("fit data: weights are read and must be positive") {
  const auto data = ParseForceTravelCsv("travel_mm,force_N,w\n0,0,1\n1,1,2.5\n", "t.csv", {"travel_mm", "force_N", "", "w"});
  CHECK(data.weight == std::vector<double>{1.0, 2.5});
  const std::string message = ForceTravelCsvError("travel_mm,force_N,w\n0,0,1\n1,1,0\n", {"travel_mm", "force_N", "", "w"});
  CHECK_THAT(message, Catch::Contains("test.csv:3:") && Catch::Contains("'w'") && Catch::Contains("> 0"));
}

TEST_CASE("fit data: every bad input gives one message with file and line and column") {
  // Missing column: names the option, the column and the columns there are.
  CHECK_THAT(ForceTravelCsvError("travel_mm,load_N\n0,0\n"),
             Catch::Contains("test.csv:1:") && Catch::Contains("'force_N'") && Catch::Contains("columns are: travel_mm, load_N"));
  // Non-numeric cell.
  CHECK_THAT(ForceTravelCsvError("travel_mm,force_N\n0,0\n1,abc\n"),
             Catch::Contains("test.csv:3:") && Catch::Contains("'force_N'") && Catch::Contains("'abc' is not a number"));
  // NaN and infinity.
  CHECK_THAT(ForceTravelCsvError("travel_mm,force_N\n0,0\nnan,1\n"), Catch::Contains("test.csv:3:") && Catch::Contains("'travel_mm'") &&
                                                            Catch::Contains("not finite"));
  CHECK_THAT(ForceTravelCsvError("travel_mm,force_N\n0,inf\n1,1\n"), Catch::Contains("test.csv:2:") && Catch::Contains("not finite"));
  // Empty cell.
  CHECK_THAT(ForceTravelCsvError("travel_mm,force_N\n0,\n1,1\n"), Catch::Contains("test.csv:2:") && Catch::Contains("'force_N'"));
  // Duplicate header.
  CHECK_THAT(ForceTravelCsvError("travel_mm,force_N,force_N\n0,0,0\n"),
             Catch::Contains("test.csv:1:") && Catch::Contains("'force_N'") && Catch::Contains("duplicate header"));
  // Wrong number of cells.
  CHECK_THAT(ForceTravelCsvError("travel_mm,force_N\n0,0\n1,2,3\n"), Catch::Contains("test.csv:3:") && Catch::Contains("3 cells; expected 2"));
  // Zero travel range.
  CHECK_THAT(ForceTravelCsvError("travel_mm,force_N\n2,0\n2,5\n2,7\n"),
             Catch::Contains("test.csv:2:") && Catch::Contains("'travel_mm'") && Catch::Contains("travel range > 0"));
  // Unknown unit suffix.
  CHECK_THAT(ForceTravelCsvError("travel_in,force_N\n0,0\n1,1\n", {"travel_in", "force_N", "", ""}),
             Catch::Contains("test.csv:1:") && Catch::Contains("'travel_in'") && Catch::Contains("_m or _mm"));
  CHECK_THAT(ForceTravelCsvError("travel_mm,force_lbf\n0,0\n1,1\n", {"travel_mm", "force_lbf", "", ""}), Catch::Contains("_N or _kN"));
  // Bad direction.
  CHECK_THAT(ForceTravelCsvError("travel_mm,force_N,d\n0,0,sideways\n1,1,up\n", {"travel_mm", "force_N", "d", ""}),
             Catch::Contains("test.csv:2:") && Catch::Contains("'d'") && Catch::Contains("'sideways'"));
  // No header, no rows.
  CHECK_THAT(ForceTravelCsvError("# only a comment\n"), Catch::Contains("test.csv") && Catch::Contains("no header"));
  CHECK_THAT(ForceTravelCsvError("travel_mm,force_N\n"), Catch::Contains("test.csv:1:") && Catch::Contains("no data rows"));
}

TEST_CASE("fit data: fewer points than parameters is refused with the file named") {
  const auto data = ParseForceTravelCsv("travel_mm,force_N\n0,0\n1,1\n2,4\n", "few.csv", {});
  FitOptions options;
  options.form.degree = 3;  // 3 free parameters, 3 points
  try {
    FitCurve(data, options);
    FAIL("expected a DataError");
  } catch (const DataError& error) {
    CHECK_THAT(std::string(error.what()), Catch::Contains("few.csv") && Catch::Contains("3 data points") &&
                                              Catch::Contains("3 free parameters"));
  }
  options.form.degree = 2;
  CHECK_NOTHROW(FitCurve(data, options));
}

TEST_CASE("fit data: loss and branch options are checked") {
  CHECK(ParseLoss("huber:20").kind == "huber");
  CHECK(ParseLoss("cauchy:0.5").scale_N == 0.5);
  CHECK(ParseLoss("squared").kind == "squared");
  CHECK_THROWS_WITH(ParseLoss("huber"), Catch::Contains("residual scale in N"));
  CHECK_THROWS_WITH(ParseLoss("huber:-1"), Catch::Contains("> 0"));
  CHECK_THROWS_WITH(ParseLoss("huber:0x10"), Catch::Contains("plain decimal"));
  CHECK_THROWS_WITH(ParseLoss("cauchy:infinity"), Catch::Contains("plain decimal"));
  CHECK(ParseLoss("huber:2.5e1").scale_N == 25.0);
  CHECK_THROWS_WITH(ParseLoss("tukey:1"), Catch::Contains("expected squared, huber"));
  CHECK_THROWS_WITH(ParseBranchSelection("both"), Catch::Contains("loading, unloading or all"));
}

}  // namespace fit_data_test
