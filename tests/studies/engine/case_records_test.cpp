// studies/engine/case_records.hpp: records ordered by id, the usable test, cases.csv with a
// failed case's message quoted on one line (RFC 4180), CSV cells of non-finite values, and
// the about-square panel layout.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "studies/engine/case_records.hpp"
#include "tests/support/case_record.hpp"

namespace studies_case_records_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using clutchopt::engine::CaseRecord;
using clutchopt::testing::MakeCaseRecord;

TEST_CASE("OrderedRecords orders by id and keeps ties in order", "[case_records]") {
  const std::vector<CaseRecord> records = {MakeCaseRecord(2, true, {}, {}), MakeCaseRecord(0, true, {}, {}), MakeCaseRecord(1, true, {1}, {}),
                                           MakeCaseRecord(1, true, {2}, {})};
  const auto ordered = clutchopt::OrderedRecords(records);
  REQUIRE(ordered.size() == 4);
  CHECK(ordered[0]->id == 0);
  CHECK(ordered[1]->inputs == std::vector<double>{1});
  CHECK(ordered[2]->inputs == std::vector<double>{2});
  CHECK(ordered[3]->id == 2);
}

TEST_CASE("CasesCsv writes inputs outputs status and the quoted error", "[case_records]") {
  const std::vector<CaseRecord> records = {MakeCaseRecord(0, true, {1.5, 2}, {3}),
                                           MakeCaseRecord(1, false, {0.25, -1}, {}, "solver \"diverged\"\nat t = 0.1 s"),
                                           MakeCaseRecord(2, true, {1, 1}, {})};  // done but outputs missing
  const std::string csv = clutchopt::CasesCsv({"x_m", "y_N"}, {"power_W"}, clutchopt::OrderedRecords(records));
  CHECK(csv ==
        "case_id,x_m,y_N,power_W,status,error\n"
        "0,1.5,2,3,done,\n"
        "1,0.25,-1,,failed,\"solver \"\"diverged\"\" at t = 0.1 s\"\n"
        "2,1,1,,failed,\"outputs missing\"\n");
  CHECK(clutchopt::RecordUsable(records[0], 2, 1));
  CHECK_FALSE(clutchopt::RecordUsable(records[1], 2, 1));
  CHECK_FALSE(clutchopt::RecordUsable(records[2], 2, 1));
}

TEST_CASE("CsvCell leaves non-finite values empty and PanelLayout is about square", "[case_records]") {
  CHECK(clutchopt::CsvCell(0.1) == "0.1");
  CHECK(clutchopt::CsvCell(std::numeric_limits<double>::quiet_NaN()).empty());
  CHECK(clutchopt::CsvCell(-std::numeric_limits<double>::infinity()).empty());
  // columns = ceil(sqrt(n)), rows = ceil(n / columns)
  CHECK(clutchopt::PanelLayout(0) == std::pair<int, int>{1, 1});
  CHECK(clutchopt::PanelLayout(1) == std::pair<int, int>{1, 1});
  CHECK(clutchopt::PanelLayout(2) == std::pair<int, int>{1, 2});
  CHECK(clutchopt::PanelLayout(5) == std::pair<int, int>{2, 3});
  CHECK(clutchopt::PanelLayout(9) == std::pair<int, int>{3, 3});
  CHECK(clutchopt::PanelLayout(10) == std::pair<int, int>{3, 4});
}

}  // namespace studies_case_records_test
