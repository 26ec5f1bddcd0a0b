// Every test case of tests/ is one that ctest can run. catch_discover_tests hands each
// TEST_CASE name to CMake as a list element, and CMake splits a list at ';': a name with a
// ';' became two tests that match nothing, and Catch2 reports "no test cases matched" with
// success, so ctest counted them as passed while none of their assertions ran (four such
// names until 2026-12-24; one of them held 451 assertions). A name that starts with '-' is
// read by Catch2 as a command-line option ("Unrecognised token") and fails.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "tests/support/text_file.hpp"

namespace test_names_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

TEST_CASE("no TEST_CASE name in tests/ contains a semicolon or starts with a dash", "[hygiene]") {
  const std::filesystem::path tests = std::filesystem::path(CLUTCHOPT_SOURCE_DIR) / "tests";
  int names = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(tests)) {
    if (entry.path().extension() != ".cpp") continue;
    const std::string source = clutchopt::testing::ReadTextFile(entry.path());
    // TEST_CASE ( "name" : the name runs to the next quote (no test name escapes one).
    for (auto at = source.find("TEST_CASE"); at != std::string::npos; at = source.find("TEST_CASE", at + 1)) {
      auto open = source.find_first_not_of(" \t\n", at + 9);
      if (open == std::string::npos || source[open] != '(') continue;
      open = source.find_first_not_of(" \t\n", open + 1);
      if (open == std::string::npos || source[open] != '"') continue;
      const auto close = source.find('"', open + 1);
      const std::string name = source.substr(open + 1, close - open - 1);
      ++names;
      INFO(entry.path().lexically_relative(tests).string() << ": TEST_CASE(\"" << name << "\")");
      CHECK(name.find(';') == std::string::npos);
      CHECK(name.rfind("-", 0) != 0);  // ctest passes the name first: Catch2 reads "--jobs ..." as an option
    }
  }
  CHECK(names > 300);  // the scan found the suite (about 400 cases)
}

}  // namespace test_names_test
