// studies/io/version.hpp: kVersion, written into every marker file and summary, is the
// project version of the top-level CMakeLists.txt (passed in as CLUTCHOPT_PROJECT_VERSION by
// tests/CMakeLists.txt), and the text of that CMakeLists.txt says so too.
#include <catch2/catch.hpp>

#include <string>

#include "studies/io/version.hpp"
#include "tests/support/text_file.hpp"

namespace studies_version_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

TEST_CASE("kVersion equals the CMake project version", "[version]") {
  CHECK(std::string(clutchopt::kVersion) == CLUTCHOPT_PROJECT_VERSION);
  // The same from the text of the top-level CMakeLists.txt: "project(clutchopt VERSION x.y.z".
  const std::string cmake = clutchopt::testing::ReadTextFile(std::string(CLUTCHOPT_SOURCE_DIR) + "/CMakeLists.txt");
  const std::string key = "project(clutchopt VERSION ";
  const auto at = cmake.find(key);
  REQUIRE(at != std::string::npos);
  const auto end = cmake.find_first_of(" )\n", at + key.size());
  CHECK(cmake.substr(at + key.size(), end - at - key.size()) == clutchopt::kVersion);
}

}  // namespace studies_version_test
