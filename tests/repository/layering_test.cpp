// The include rules of tests/repository/layering_rules.hpp hold over the whole source tree, and the
// check finds each kind of planted violation, naming file and line.
#include <catch2/catch.hpp>

#include <filesystem>

#include "tests/repository/layering_rules.hpp"
#include "tests/support/text_file.hpp"

namespace {

using clutchopt::testing::IncludeRuleViolations;
using clutchopt::testing::SourceFile;

std::vector<SourceFile> LibrarySources() {
  namespace fs = std::filesystem;
  const fs::path root(CLUTCHOPT_SOURCE_DIR);
  std::vector<SourceFile> files;
  for (const char* library : {"model", "fit", "uq", "simulate", "optimize", "analysis", "studies"}) {
    if (!fs::exists(root / library)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(root / library)) {
      const auto extension = entry.path().extension();
      if (!entry.is_regular_file() || (extension != ".hpp" && extension != ".cpp")) continue;
      files.push_back({fs::relative(entry.path(), root).generic_string(), clutchopt::testing::ReadTextFile(entry.path())});
    }
  }
  return files;
}

std::vector<std::string> ViolationsOf(const std::string& path, const std::string& text) {
  return IncludeRuleViolations({{path, text}});
}

}  // namespace

TEST_CASE("Layering: every library file keeps the include rules of the layers", "[layering]") {
  const auto files = LibrarySources();
  REQUIRE(files.size() > 100);
  const auto violations = IncludeRuleViolations(files);
  std::string listed;
  for (const auto& line : violations) listed += line + "\n";
  INFO(listed);
  CHECK(violations.empty());
}

TEST_CASE("Layering: the include check reports a planted violation of each rule with file and line", "[layering]") {
  // A lower library including a higher one.
  auto found = ViolationsOf("model/lever.hpp", "#pragma once\n#include \"simulate/fixed_step.hpp\"\n");
  REQUIRE(found.size() == 1);
  CHECK(found[0].starts_with("model/lever.hpp:2: includes simulate/fixed_step.hpp: model/ is below simulate/"));
  CHECK(ViolationsOf("uq/doe_sampling.cpp", "#include \"analysis/surface.hpp\"").size() == 1);
  CHECK(ViolationsOf("optimize/solver.cpp", "  #  include \"studies/io/text.hpp\"").size() == 1);
  // Files and formats below studies/.
  CHECK(ViolationsOf("uq/sobol_indices.cpp", "#include <fstream>").size() == 1);
  CHECK(ViolationsOf("fit/fit.cpp", "#include <nlohmann/json.hpp>").size() == 1);
  CHECK(ViolationsOf("analysis/surface.cpp", "#include <filesystem>").size() == 1);
  // Inside studies/.
  CHECK(ViolationsOf("studies/io/text.hpp", "#include \"studies/engine/case_store.hpp\"").size() == 1);
  CHECK(ViolationsOf("studies/io/parameter_file.cpp", "#include \"studies/kinds/fit_section.hpp\"").size() == 1);
  CHECK(ViolationsOf("studies/engine/case_engine.cpp", "#include \"studies/kinds/doe_section.hpp\"").size() == 1);
  CHECK(ViolationsOf("studies/kinds/doe_section.cpp", "#include \"studies/study_runner.hpp\"").size() == 1);
  CHECK(ViolationsOf("studies/kinds/doe_section.cpp", "#include \"studies/cli/commands.hpp\"").size() == 1);
  CHECK(ViolationsOf("studies/study_runner.cpp", "#include \"studies/cli/commands.hpp\"").size() == 1);
  found = ViolationsOf("studies/kinds/pareto_section.cpp", "\n\n#include \"studies/kinds/co_design_section.hpp\"");
  REQUIRE(found.size() == 1);
  CHECK(found[0] == "studies/kinds/pareto_section.cpp:3: includes studies/kinds/co_design_section.hpp: a kind includes no "
                    "other kind (pareto includes co_design)");
  CHECK(ViolationsOf("studies/kinds/optimize_common.hpp", "#include \"studies/kinds/optimize_section.hpp\"").size() == 1);
  CHECK(ViolationsOf("studies/kinds/doe_section.cpp", "#include <sqlite3.h>").size() == 1);
  CHECK(ViolationsOf("studies/io/output_directory.cpp", "#include <CLI/CLI.hpp>").size() == 1);
  CHECK(ViolationsOf("model/lever.hpp", "#include \"tests/support/run_command.hpp\"").size() == 1);
}

TEST_CASE("Layering: the include check allows what the layers allow", "[layering]") {
  CHECK(ViolationsOf("simulate/adaptive.cpp", "#include \"model/lever.hpp\"\n#include \"uq/doe_sampling.hpp\"\n#include <cmath>").empty());
  CHECK(ViolationsOf("studies/kinds/doe_section.cpp",
                     "#include \"studies/kinds/doe_section.hpp\"\n#include \"studies/kinds/section_kind.hpp\"\n"
                     "#include \"studies/io/text.hpp\"\n#include \"studies/engine/case_section.hpp\"\n#include <fstream>")
            .empty());
  CHECK(ViolationsOf("studies/kinds/optimum_surface_output.cpp", "#include \"studies/kinds/optimum_surface_section.hpp\"").empty());
  CHECK(ViolationsOf("studies/engine/study_database.cpp", "#include \"studies/io/input_error.hpp\"\n#include <sqlite3.h>").empty());
  CHECK(ViolationsOf("studies/study_runner.cpp", "#include \"studies/kinds/doe_section.hpp\"").empty());
  CHECK(ViolationsOf("studies/cli/command_run.cpp", "#include \"studies/study_runner.hpp\"\n#include <CLI/CLI.hpp>").empty());
  CHECK(ViolationsOf("tests/anything_test.cpp", "#include \"studies/cli/commands.hpp\"").empty());
  // An include inside a comment line is not an include.
  CHECK(ViolationsOf("model/lever.hpp", "// #include \"studies/io/text.hpp\"").empty());
}
