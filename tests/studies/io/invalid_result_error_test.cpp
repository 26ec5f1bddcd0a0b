// studies/io/invalid_result_error.hpp: the error of a result outside the model's validity
// keeps its message, escapes control bytes as InputError does, and is not an InputError
// (the CLI maps it to exit 3, InputError to 2: tests/studies/valid_travel_reach_test.cpp).
#include <catch2/catch.hpp>

#include <stdexcept>
#include <string>

#include "studies/io/input_error.hpp"
#include "studies/io/invalid_result_error.hpp"

namespace studies_invalid_result_error_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using clutchopt::InputError;
using clutchopt::InvalidResultError;

TEST_CASE("InvalidResultError keeps a plain message, escapes control bytes and is no InputError", "[invalid_result_error]") {
  const std::string plain = "simulation hold, variant 'run': the trajectory leaves the diaphragm's valid travel at t = 1.005 s";
  CHECK(std::string(InvalidResultError(plain).what()) == plain);
  CHECK(std::string(InvalidResultError(std::string("variant 'a\x1B[31m'")).what()) == "variant 'a\\x1B[31m'");
  const InvalidResultError error("x");
  const std::runtime_error& base = error;
  CHECK(dynamic_cast<const InputError*>(&base) == nullptr);
  CHECK(dynamic_cast<const InvalidResultError*>(&base) != nullptr);
}

}  // namespace studies_invalid_result_error_test
