// model/plain_text.hpp: Trim and JoinNames, the one copy fit/, optimize/ and studies/ share.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "model/plain_text.hpp"

namespace model_plain_text_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

TEST_CASE("Trim removes spaces, tabs and line ends at both ends only", "[text]") {
  CHECK(clutchopt::Trim("  a b\t\r\n") == "a b");
  CHECK(clutchopt::Trim("\t\n") == "");
  CHECK(clutchopt::Trim("") == "");
  CHECK(clutchopt::Trim("x") == "x");
  CHECK(clutchopt::Trim(" \"1.5\" ") == "\"1.5\"");
}

TEST_CASE("JoinNames lists names as a message offers them", "[text]") {
  CHECK(clutchopt::JoinNames({}) == "");
  CHECK(clutchopt::JoinNames({"sobol"}) == "sobol");
  CHECK(clutchopt::JoinNames({"full-factorial", "latin-hypercube", "sobol"}) == "full-factorial, latin-hypercube, sobol");
}

}  // namespace model_plain_text_test
