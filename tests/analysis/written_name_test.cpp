// analysis/written_name.hpp: a name and its values as the user wrote them, from the SI ones.
#include <catch2/catch.hpp>

#include <string>

#include "analysis/written_name.hpp"

namespace analysis_written_name_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using clutchopt::WrittenName;

TEST_CASE("a name written in SI shows as it is, with its values", "[written_name]") {
  const WrittenName si;
  CHECK(si.Shown(std::string("piston_travel_m")) == "piston_travel_m");
  CHECK(si.Shown(0.015) == 0.015);
  CHECK(si.Shown(1.0 / 3.0) == 1.0 / 3.0);  // untouched, every digit
}

TEST_CASE("a name written in mm shows as written, its SI values in mm to 15 digits", "[written_name]") {
  const WrittenName mm{"piston_travel_mm", 1e-3};
  CHECK(mm.Shown(std::string("piston_travel_m")) == "piston_travel_mm");
  // 0.0013 m / 1e-3 is 1.2999999999999998 in double; written, it was 1.3.
  CHECK(0.0013 / 1e-3 != 1.3);
  CHECK(mm.Shown(0.0013) == 1.3);
  CHECK(mm.Shown(0.0082) == 8.2);
  CHECK(mm.Shown(9.0 * 1e-3) == 9.0);
  CHECK(mm.Shown(0.0) == 0.0);
  CHECK(mm.Shown(-1e-3) == -1.0);
}

}  // namespace analysis_written_name_test
