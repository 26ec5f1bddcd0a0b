// studies/io/text.hpp: the UTF-8 check and the escaping that names in messages go through,
// and the first-difference text of --resume's "its cases changed" message.
#include <catch2/catch.hpp>

#include <string>

#include "studies/io/text.hpp"

namespace studies_text_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using clutchopt::EscapedForMessage;
using clutchopt::FirstDifference;
using clutchopt::FirstInvalidUtf8;

TEST_CASE("FirstInvalidUtf8 accepts UTF-8 and finds the first byte that is not", "[text]") {
  constexpr auto valid = std::string::npos;
  // Valid: ASCII, 2-, 3- and 4-byte forms, the largest code point U+10FFFF.
  CHECK(FirstInvalidUtf8("") == valid);
  CHECK(FirstInvalidUtf8("results/my_run") == valid);
  CHECK(FirstInvalidUtf8("caf\xC3\xA9") == valid);          // é
  CHECK(FirstInvalidUtf8("\xE2\x82\xAC 5") == valid);       // €
  CHECK(FirstInvalidUtf8("\xF0\x9F\x98\x80") == valid);     // U+1F600
  CHECK(FirstInvalidUtf8("\xF4\x8F\xBF\xBF") == valid);     // U+10FFFF
  // Invalid (RFC 3629): Latin-1, a lone continuation byte, a truncated sequence, overlong
  // forms, a UTF-16 surrogate, above U+10FFFF.
  CHECK(FirstInvalidUtf8("caf\xE9.csv") == 3);
  CHECK(FirstInvalidUtf8("a\x80") == 1);
  CHECK(FirstInvalidUtf8("ab\xE2\x82") == 2);
  CHECK(FirstInvalidUtf8("\xC0\xAF") == 0);                 // overlong '/'
  CHECK(FirstInvalidUtf8("\xE0\x80\xAF") == 0);             // overlong, 3 bytes
  CHECK(FirstInvalidUtf8("x\xED\xA0\x80") == 1);            // U+D800
  CHECK(FirstInvalidUtf8("\xF4\x90\x80\x80") == 0);         // U+110000
  CHECK(FirstInvalidUtf8("\xF8\x88\x80\x80\x80") == 0);     // 5-byte form
}

TEST_CASE("EscapedForMessage shows bytes outside printable ASCII as \\xNN", "[text]") {
  CHECK(EscapedForMessage("plain name_1.csv") == "plain name_1.csv");
  CHECK(EscapedForMessage("caf\xE9") == "caf\\xE9");
  CHECK(EscapedForMessage(std::string("a\0b\x1B[31m", 8)) == "a\\x00b\\x1B[31m");
}

TEST_CASE("FirstDifference shows the change inside a long line, not its common start", "[text]") {
  const std::string head(200, 'a');
  const std::string recorded = "line one\n" + head + "from = 20.0, to = 40.0" + std::string(300, 'z') + "\n";
  const std::string current = "line one\n" + head + "from = 95.0, to = 99.0" + std::string(300, 'z') + "\n";
  const std::string text = FirstDifference(recorded, current);
  INFO(text);
  // Both sides start 40 bytes before the first differing character (column 208) and
  // show 120 bytes: the change is visible, and the two sides differ.
  CHECK(text == "'..." + std::string(33, 'a') + "from = 20.0, to = 40.0" + std::string(65, 'z') + "...' -> '..." +
                    std::string(33, 'a') + "from = 95.0, to = 99.0" + std::string(65, 'z') + "...'");
  CHECK(FirstDifference("a\nb\n", "a\nb\nc\n") == "'(nothing)' -> 'c'");
  CHECK(FirstDifference("a\nb", "a\nc") == "'b' -> 'c'");
  CHECK(FirstDifference("same", "same") == "signatures differ");
}

}  // namespace studies_text_test
