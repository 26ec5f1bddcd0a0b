// tests/ mirrors the source tree (docs/testing.md): a test file tests/FOLDER/NAME_test.cpp of
// a library folder tests FOLDER/NAME.hpp or .cpp, or one aspect of it as
// FOLDER/MODULE_ASPECT_test.cpp; and every module of the folders below the study files
// (uq/, analysis/, studies/io/, studies/engine/) has a test file of its own. Two places hold
// tests of more than one module, by design: tests/studies/ itself (what a whole `clutchopt`
// run guarantees: data safety, signals, bounded work, garbage input) and
// tests/model/property_test.cpp (physical laws over random designs of the whole model).
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace test_layout_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

namespace fs = std::filesystem;

const fs::path kSource = CLUTCHOPT_SOURCE_DIR;
const std::vector<std::string> kLibraryFolders = {"model",    "fit",         "uq",         "simulate",      "optimize",
                                                  "analysis", "studies/cli", "studies/io", "studies/kinds", "studies/engine"};
const std::set<std::string> kWholeModelTests = {"model/property"};

/// The modules of `folder` (file names without .hpp or .cpp), not looking into subfolders.
std::set<std::string> ModulesOf(const std::string& folder) {
  std::set<std::string> modules;
  for (const auto& entry : fs::directory_iterator(kSource / folder)) {
    const auto extension = entry.path().extension();
    if (entry.is_regular_file() && (extension == ".hpp" || extension == ".cpp")) modules.insert(entry.path().stem().string());
  }
  return modules;
}

/// The test files' base names (without _test.cpp) in tests/`folder`.
std::set<std::string> TestsOf(const std::string& folder) {
  std::set<std::string> tests;
  const fs::path path = kSource / "tests" / folder;
  if (!fs::is_directory(path)) return tests;
  for (const auto& entry : fs::directory_iterator(path)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && name.ends_with("_test.cpp")) tests.insert(name.substr(0, name.size() - 9));
  }
  return tests;
}

/// Whether test base name `test` is module `module` or one aspect of it (module_aspect).
bool Tests(const std::string& test, const std::string& module) { return test == module || test.starts_with(module + "_"); }

TEST_CASE("every test file of a library folder names a module of that folder", "[hygiene]") {
  int files = 0;
  for (const auto& folder : kLibraryFolders) {
    const auto modules = ModulesOf(folder);
    for (const auto& test : TestsOf(folder)) {
      ++files;
      if (kWholeModelTests.count(folder + "/" + test)) continue;
      INFO("tests/" << folder << "/" << test << "_test.cpp");
      CHECK(std::any_of(modules.begin(), modules.end(), [&](const std::string& m) { return Tests(test, m); }));
    }
  }
  CHECK(files > 80);  // the scan found the suite
}

TEST_CASE("every module of uq, analysis, studies/io and studies/engine has its own test file", "[hygiene]") {
  for (const std::string folder : {"uq", "analysis", "studies/io", "studies/engine"}) {
    const auto tests = TestsOf(folder);
    for (const auto& module : ModulesOf(folder)) {
      INFO(folder << "/" << module << " has no tests/" << folder << "/" << module << "_test.cpp");
      CHECK(std::any_of(tests.begin(), tests.end(), [&](const std::string& t) { return Tests(t, module); }));
    }
  }
}

TEST_CASE("the layout check fails on a test file that names no module", "[hygiene]") {
  const std::set<std::string> modules = {"lever", "quasi_static"};
  const auto named = [&](const std::string& test) {
    return std::any_of(modules.begin(), modules.end(), [&](const std::string& m) { return Tests(test, m); });
  };
  CHECK(named("lever"));
  CHECK(named("quasi_static_inverse"));
  CHECK_FALSE(named("levers"));
  CHECK_FALSE(named("quasi"));
}

}  // namespace test_layout_test
