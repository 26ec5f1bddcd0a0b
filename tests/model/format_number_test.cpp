// FormatNumber (model/format_number.hpp): 15 significant digits when they read back as the
// same double, 17 otherwise; every value written reads back exactly.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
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

// The definition by the C library: "%.15g" when strtod reads it back as the same double, else "%.17g".
std::string PrintfForm(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.15g", value);
  if (std::strtod(buffer, nullptr) != value) std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

TEST_CASE("FormatNumber writes snprintf's text for random bit patterns and decimal magnitudes", "[format]") {
  std::mt19937_64 rng(27);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int mismatches = 0, seventeen = 0;
  for (int k = 0; k < 200000; ++k) {
    double value = 0.0;
    if (k % 2 == 0) {
      const std::uint64_t bits = rng();  // any double: subnormals, NaNs with payloads, infinities
      std::memcpy(&value, &bits, sizeof value);
    } else {
      value = unit(rng) * std::pow(10.0, double(static_cast<int>(rng() % 41) - 20));
    }
    const std::string expected = PrintfForm(value), text = FormatNumber(value);
    if (text != expected && mismatches++ < 5) FAIL_CHECK(text << " != snprintf's " << expected);
    seventeen += expected.find_first_of("e") == std::string::npos && expected.size() > 18 ? 1 : 0;
  }
  for (double value : {0.0, -0.0, 4.9e-324, -4.9e-324, 2.2250738585072014e-308, 1.7976931348623157e308, 1e15, 1e16, 1e-5, 1e-4,
                       123456789012345678.0, -std::numeric_limits<double>::infinity()}) {
    INFO(PrintfForm(value));
    CHECK(FormatNumber(value) == PrintfForm(value));
  }
  CHECK(mismatches == 0);
  CHECK(seventeen > 1000);  // the 17-digit branch was taken
}

}  // namespace model_format_number_test
