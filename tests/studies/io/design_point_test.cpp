// studies/io/design_point.hpp: ReadDesignPoint with `design` values (SI and _mm), with
// `design_from` an optimisation summary written into a unique temporary folder (its
// non-auxiliary variables set, the largest difference of its other parameters from the
// study's computed by hand), the refusals naming file, line and field, and DesignPointJson.
#include <catch2/catch.hpp>

#include <fstream>
#include <string>

#include "studies/io/design_point.hpp"
#include "studies/io/input_error.hpp"
#include "studies/io/json.hpp"
#include "studies/io/toml_fields.hpp"
#include "tests/support/input_error_of.hpp"
#include "tests/support/temporary_directory.hpp"

namespace studies_design_point_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

DesignPoint ReadDesignFrom(const std::string& file, const std::string& text) {
  const toml::table root = toml::parse(text, std::string_view(file));
  return ReadDesignPoint(TomlContext{*root["robust"].as_table(), file, "robust[1]"}, ResolvedParameters{});
}

std::string DesignErrorOf(const std::string& file, const std::string& text) { return clutchopt::testing::InputErrorOf([&] { ReadDesignFrom(file, text); }); }

TEST_CASE("ReadDesignPoint sets the design values in SI", "[design_point]") {
  const DesignPoint design = ReadDesignFrom("study.toml",
                                            "[robust]\ndesign = { \"spring.preload\" = 8000.0, \"lever.piston_arm_mm\" = 30.0 }\n");
  CHECK(design.params.spring.preload == 8000.0);
  CHECK(design.params.lever.piston_arm == Approx(0.030).epsilon(1e-15));
  REQUIRE(design.values.size() == 2);
  CHECK(design.values[0].first == "lever.piston_arm");  // toml++ tables iterate by key
  CHECK(design.values[1] == std::pair<std::string, double>{"spring.preload", 8000.0});
  CHECK(design.source == "study parameters with the section's design values");
  const Json j = DesignPointJson(design);
  CHECK(j["source"] == design.source);
  CHECK(j["values"]["spring.preload"] == 8000.0);
  CHECK_FALSE(j.contains("largest_relative_difference_from_the_optimisation_parameters"));
  // No keys: the study's parameters.
  CHECK(ReadDesignFrom("study.toml", "[robust]\n").source == "study parameters");
}

TEST_CASE("ReadDesignPoint refuses a value out of range or an unknown parameter", "[design_point]") {
  CHECK(DesignErrorOf("study.toml", "[robust]\n\ndesign = { \"spring.preload\" = 2e5 }\n") ==
        "study.toml:3: robust[1].design.spring.preload: 200000 N is out of range; allowed [0, 100000] N");
  CHECK(DesignErrorOf("study.toml", "[robust]\ndesign = { \"lever.piston_arm_mm\" = 2000 }\n") ==
        "study.toml:2: robust[1].design.lever.piston_arm_mm: 2000 mm is out of range; allowed [0.1, 1000] mm");
  CHECK(DesignErrorOf("study.toml", "[robust]\ndesign = { \"spring.colour\" = 1 }\n").starts_with("study.toml:2: robust[1].design.spring.colour: "));
}

TEST_CASE("ReadDesignPoint takes an optimisation's variables from design_from", "[design_point]") {
  const testing::TemporaryDirectory folder("design_point");
  // The study's spring.stiffness is 7e4 N/m (Table 3, docs/model.md); the optimisation's 8e4:
  // relative difference |7e4 - 8e4| / 8e4 = 0.125.
  std::ofstream(folder / "summary.json") << R"({"kind":"optimize","name":"sizing","feasible":true,"objective":1.5,
    "results":[{"feasible":true,"objective":2.5,"algorithm":"cobyla","variables":[{"name":"spring.preload","value":5000}]},
               {"feasible":true,"objective":1.5,"algorithm":"slsqp","variables":[{"name":"spring.preload","value":6000},
                                                                                 {"name":"slack","value":1,"auxiliary":true}]}],
    "parameters":{"fields":{"spring.stiffness":{"value":80000},"spring.preload":{"value":1}}}})";
  const std::string study = (folder / "study.toml").string();
  const DesignPoint design = ReadDesignFrom(study, "[robust]\ndesign_from = { summary = \"summary.json\" }\n");
  CHECK(design.params.spring.preload == 6000.0);  // the result whose objective is the optimum's
  CHECK(design.values == std::vector<std::pair<std::string, double>>{{"spring.preload", 6000.0}});
  CHECK(design.source == (folder / "summary.json").string() + " (section sizing, slsqp)");
  CHECK(design.largest_difference_parameter == "spring.stiffness");
  CHECK(design.largest_parameter_difference == Approx(0.125).epsilon(1e-12));
  const std::string infeasible = (folder / "bad.json").string();
  std::ofstream(infeasible) << R"({"kind":"optimize","feasible":false})";
  CHECK(DesignErrorOf(study, "[robust]\ndesign_from = { summary = \"bad.json\" }\n") ==
        study + ":2: robust[1].design_from.summary: " + infeasible +
            ": the optimisation found no feasible optimum (feasible = false); nothing to evaluate");
  CHECK(DesignErrorOf(study, "[robust]\ndesign_from = { summary = \"summary.json\", other = 1 }\n") ==
        study + ":2: robust[1].design_from.other: unknown key; expected one of: summary, section");
}

}  // namespace studies_design_point_test
