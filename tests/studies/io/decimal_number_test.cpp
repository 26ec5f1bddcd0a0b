// studies/io/decimal_number.hpp: ParseDecimalNumber reads the whole text as a plain finite
// decimal and refuses what the header documents (hex, inf, nan, trailing text, any blanks,
// doubled signs); the accepted values are compared with their exact binary values.
#include <catch2/catch.hpp>

#include <optional>
#include <string>

#include "studies/io/decimal_number.hpp"

namespace studies_decimal_number_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using clutchopt::ParseDecimalNumber;

TEST_CASE("ParseDecimalNumber reads the documented decimal forms exactly", "[decimal_number]") {
  // Values whose binary form is exact, so == is the right comparison.
  CHECK(ParseDecimalNumber("7e4") == std::optional<double>(70000.0));
  CHECK(ParseDecimalNumber("-0.25") == std::optional<double>(-0.25));
  CHECK(ParseDecimalNumber("+3") == std::optional<double>(3.0));
  CHECK(ParseDecimalNumber(".5") == std::optional<double>(0.5));
  CHECK(ParseDecimalNumber("1.5E-3") == std::optional<double>(1.5e-3));
  CHECK(ParseDecimalNumber("36") == std::optional<double>(36.0));
  // Leading octal-looking zeros are decimal: "010" is ten, not eight.
  CHECK(ParseDecimalNumber("010") == std::optional<double>(10.0));
}

TEST_CASE("ParseDecimalNumber refuses hexadecimal infinities NaN and trailing text", "[decimal_number]") {
  for (const std::string text : {"0x10", "0X1p3", "inf", "-inf", "Infinity", "nan", "NaN", "1e400", "-1e400", "",
                                 "   ", "12abc", "1,5", "1 2", " 1", "1 ", "\t1", "1\t", "1\n", "4\r\n", "  2.5\t", "--1", "+-1", "++1", "+", "-", ".", "e5", "1e", "1.2.3"}) {
    INFO("text '" << text << "'");
    CHECK_FALSE(ParseDecimalNumber(text).has_value());
  }
}

}  // namespace studies_decimal_number_test
