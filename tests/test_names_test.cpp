// Every test case of tests/ is one that ctest can run. catch_discover_tests hands each
// TEST_CASE name to CMake as a list element, and CMake splits a list at ';': a name with a
// ';' became two tests that match nothing, and Catch2 reports "no test cases matched" with
// success, so ctest counted them as passed while none of their assertions ran (four such
// names until 2026-12-24; one of them held 451 assertions).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace test_names_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

TEST_CASE("no TEST_CASE name in tests/ contains a semicolon", "[hygiene]") {
  const std::filesystem::path tests = std::filesystem::path(CLUTCHOPT_SOURCE_DIR) / "tests";
  const std::regex name(R"re(TEST_CASE\s*\(\s*"([^"]*)")re");
  int names = 0;
  for (const auto& entry : std::filesystem::directory_iterator(tests)) {
    if (entry.path().extension() != ".cpp") continue;
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    const std::string source = text.str();
    for (std::sregex_iterator it(source.begin(), source.end(), name), end; it != end; ++it) {
      ++names;
      INFO(entry.path().filename().string() << ": TEST_CASE(\"" << (*it)[1] << "\")");
      CHECK((*it)[1].str().find(';') == std::string::npos);
    }
  }
  CHECK(names > 300);  // the scan found the suite (about 400 cases)
}

}  // namespace test_names_test
