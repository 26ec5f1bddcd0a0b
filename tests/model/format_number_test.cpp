// FormatNumber (model/format_number.hpp): 15 significant digits when they read back as the
// same double, 17 otherwise; every value written reads back exactly.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "model/format_number.hpp"

namespace model_format_number_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using clutchopt::FormatNumber;

TEST_CASE("FormatNumber writes the short form when it reads back, the 17-digit one otherwise", "[format]") {
  CHECK(FormatNumber(0.1) == "0.1");
  CHECK(FormatNumber(3000.0) == "3000");
  CHECK(FormatNumber(-2.5e-7) == "-2.5e-07");
  CHECK(FormatNumber(1e100) == "1e+100");
  CHECK(FormatNumber(1.0 / 3.0) == "0.33333333333333331");     // %.15g gives 0.333333333333333
  CHECK(FormatNumber(0.1 + 0.2) == "0.30000000000000004");
  CHECK(FormatNumber(std::numeric_limits<double>::infinity()) == "inf");
  CHECK(FormatNumber(std::nan("")) == "nan");
}

TEST_CASE("FormatNumber round-trips every double it writes", "[format]") {
  double x = 1.0;
  for (int k = 0; k < 2000; ++k) {
    x = std::nextafter(x * 1.37, 0.0);  // wander through mantissas and exponents
    if (x > 1e300) x = 1e-300;
    for (double value : {x, -x}) {
      const std::string text = FormatNumber(value);
      INFO(text);
      CHECK(std::strtod(text.c_str(), nullptr) == value);
      CHECK(text.size() <= 24);
    }
  }
}

}  // namespace model_format_number_test
