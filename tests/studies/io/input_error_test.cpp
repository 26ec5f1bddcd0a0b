// studies/io/input_error.hpp: Location's "file:line: " and "file: " prefixes, and the
// message of InputError made safe to print (control bytes and bytes that are not UTF-8 as
// \xNN, a NUL inside kept visible instead of ending what()).
#include <catch2/catch.hpp>

#include <stdexcept>
#include <string>

#include "studies/io/input_error.hpp"

namespace studies_input_error_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using clutchopt::InputError;
using clutchopt::Location;

TEST_CASE("Location gives file and line or the file alone", "[input_error]") {
  CHECK(Location("study.toml", 12) == "study.toml:12: ");
  CHECK(Location("study.toml", 1) == "study.toml:1: ");
  CHECK(Location("study.toml", 0) == "study.toml: ");   // line unknown
  CHECK(Location("study.toml", -3) == "study.toml: ");
}

TEST_CASE("InputError keeps a plain message and escapes control bytes", "[input_error]") {
  const std::string plain = Location("fig13.toml", 12) + "surface[1].x.points: 1 is out of range; allowed [2, 100000]";
  CHECK(std::string(InputError(plain).what()) == "fig13.toml:12: surface[1].x.points: 1 is out of range; allowed [2, 100000]");
  // A NUL and an ESC from a file's text, and a Latin-1 byte: shown as \xNN.
  const std::string raw("data.csv:2: name: 'a\0b\x1B[31m caf\xE9'", 33);
  CHECK(std::string(InputError(raw).what()) == "data.csv:2: name: 'a\\x00b\\x1B[31m caf\\xE9'");
  // UTF-8 such as a unit's micro sign stays.
  CHECK(std::string(InputError("x: 5 \xC2\xB5m").what()) == "x: 5 \xC2\xB5m");
  // It is a runtime_error: the CLI's catch of std::exception sees it.
  const std::runtime_error& base = InputError("file: bad");
  CHECK(std::string(base.what()) == "file: bad");
}

}  // namespace studies_input_error_test
