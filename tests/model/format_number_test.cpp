// FormatNumber (model/format_number.hpp): 15 significant digits when they read back as the
// same double, 17 otherwise; every value written reads back exactly. FormatShortest (the
// shortest round trip for messages) and FormatAtMost (an allowed range's upper end) beside it.
#include "model/format_number.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace model_format_number_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using clutchopt::FormatAtMost;
using clutchopt::FormatNumber;
using clutchopt::FormatShortest;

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

TEST_CASE("FormatShortest: %.15g when it reads back, else the fewest digits that do", "[format]") {
  CHECK(FormatShortest(1.0 / 3.0) == "0.3333333333333333");  // 16 digits, one fewer than FormatNumber's
  CHECK(std::strtod("0.3333333333333333", nullptr) == 1.0 / 3.0);
  CHECK(std::strtod("0.333333333333333", nullptr) != 1.0 / 3.0);  // and 15 are too few
  CHECK(FormatShortest(0.1 + 0.2) == "0.30000000000000004");  // 17 needed
  CHECK(FormatShortest(100000.0) == "100000");  // as written, not 1e+05
  CHECK(FormatShortest(15.0) == "15");
  CHECK(FormatShortest(-0.0) == "0");
  CHECK(FormatShortest(-2.5e-7) == "-2.5e-07");
  double x = 1.0;
  for (int k = 0; k < 2000; ++k) {
    x = std::nextafter(x * 1.37, 0.0);
    if (x > 1e300) x = 1e-300;
    const std::string text = FormatShortest(x);
    INFO(text);
    CHECK(std::strtod(text.c_str(), nullptr) == x);
    CHECK(text.size() <= FormatNumber(x).size());
  }
}

TEST_CASE("FormatAtMost states 9 digits, rounded down where %.9g rounds up", "[format]") {
  CHECK(FormatAtMost(10.0) == "10");
  CHECK(FormatAtMost(std::atan(0.01 / 0.06)) == "0.165148677");
  CHECK(FormatAtMost(2.0 / 3.0) == "0.666666666");  // %.9g rounds up to 0.666666667
}

// Over random values, both signs and many magnitudes: never above the value (subtracting a
// relative 1e-9 and printing "%.9g" again rounded up for 935 of 10000, e.g. 2252.8855694786
// gave "2252.88557"), and at most one unit of the 9th digit below it (10^(floor(log10 |v|) - 8)).
TEST_CASE("FormatAtMost states 9 digits never above the value", "[format]") {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(1.0, 10.0);
  std::uniform_int_distribution<int> decade(-12, 12);
  std::vector<double> values = {9.9999999999, 1.0000000004, 99999999950.0, 2252.8855694786, -0.6666666666666666};
  for (int k = 0; k < 20000; ++k) values.push_back((k % 2 ? -1.0 : 1.0) * unit(rng) * std::pow(10.0, decade(rng)));
  for (const double value : values) {
    const std::string text = FormatAtMost(value);
    INFO(value << " " << text);
    const double stated = std::strtod(text.c_str(), nullptr);
    CHECK(stated <= value);
    CHECK(stated >= value - 1.0000001 * std::pow(10.0, std::floor(std::log10(std::fabs(value))) - 8));
    std::size_t significant = 0;  // 9 significant digits at most
    for (const char c : text.substr(0, text.find('e')))
      if (c >= '0' && c <= '9' && (significant > 0 || c != '0')) ++significant;
    CHECK(significant <= 9);
  }
}

}  // namespace model_format_number_test
