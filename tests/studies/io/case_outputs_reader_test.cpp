// studies/io/case_outputs_reader.hpp: ReadCaseOutputs on study tables (each output's kind,
// a scenario's values and defaults, the operating point), the refusals naming file, line and
// field, CheckCaseOutputsAt at the paper's parameters, and the summary JSON.
#include <catch2/catch.hpp>

#include <string>

#include "analysis/case_outputs.hpp"
#include "model/actuator_params.hpp"
#include "studies/io/case_outputs_reader.hpp"
#include "studies/io/input_error.hpp"
#include "studies/io/json.hpp"
#include "studies/io/toml_fields.hpp"
#include "tests/support/input_error_of.hpp"

namespace studies_case_outputs_reader_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

CaseOutputSpec ReadOutputsFrom(const std::string& text) {
  const toml::table root = toml::parse(text, std::string_view("study.toml"));
  CaseOutputSpec spec;
  ReadCaseOutputs(TomlContext{*root["doe"].as_table(), "study.toml", "doe[1]"}, spec);
  return spec;
}

std::string OutputsErrorOf(const std::string& text) { return clutchopt::testing::InputErrorOf([&] { ReadOutputsFrom(text); }); }

TEST_CASE("ReadCaseOutputs reads the outputs their kinds and a scenario", "[case_outputs_reader]") {
  const CaseOutputSpec spec = ReadOutputsFrom(
      "[doe]\n"
      "outputs = [\"aiding_force_N\", \"min_spring_force_N\", \"fast.t90_s\"]\n"
      "at = { lever_angle_rad = 0.1 }\n"
      "target_normal_force_N = 2500.0\n"
      "scenarios = [{ name = \"fast\", duration_s = 0.5, integrator = \"rk4\" }]\n");
  REQUIRE(spec.outputs.size() == 3);
  CHECK(spec.outputs[0].kind == CaseOutputKind::quasi_static);
  CHECK(spec.outputs[1].kind == CaseOutputKind::over_travel);
  CHECK(spec.outputs[2].kind == CaseOutputKind::closed_loop);
  CHECK(spec.outputs[2].quantity == "t90_s");
  CHECK(spec.outputs[2].scenario == 0);
  CHECK(spec.at_variable == "lever_angle_rad");
  CHECK(spec.at_value == 0.1);
  CHECK(spec.target_normal_force_N == 2500.0);
  REQUIRE(spec.scenarios.size() == 1);
  CHECK(spec.scenarios[0].name == "fast");
  CHECK(spec.scenarios[0].duration_s == 0.5);
  CHECK(spec.scenarios[0].integrator == "rk4");
  CHECK(spec.scenarios[0].step_time_s == 0.01);  // StepScenario's default
  Json j;
  AddCaseOutputsJson(spec, j);
  CHECK(j["outputs"][2] == Json{{"name", "fast.t90_s"}, {"kind", "closed-loop"}, {"scenario", "fast"}});
  CHECK(j["outputs"][0]["kind"] == "quasi-static");
  CHECK(j["operating_point"] == Json{{"lever_angle_rad", 0.1}});
  CHECK(j["over_travel_target_normal_force_N"] == 2500.0);
  CHECK(j["scenarios"][0]["duration_s"] == 0.5);
}

TEST_CASE("CheckCaseOutputsAt evaluates the outputs at the study's parameters", "[case_outputs_reader]") {
  const toml::table root = toml::parse("[doe]\noutputs = [\"aiding_force_N\", \"min_spring_force_N\"]\nat = { piston_force_N = 1e9 }\n",
                                       std::string_view("study.toml"));
  const TomlContext doe{*root["doe"].as_table(), "study.toml", "doe[1]"};
  CaseOutputSpec spec;
  ReadCaseOutputs(doe, spec);  // 1e9 N is a compressive force: accepted when read
  const ActuatorParams<double> paper;  // Table 3
  // 1 GN is beyond any piston force of the paper's diaphragm over its valid travel: refused
  // by the reach rule (OperatingReachError) as a normal force would be.
  try {
    CheckCaseOutputsAt(doe, spec, paper, {});
    FAIL("no InputError for an unreachable operating point");
  } catch (const InputError& error) {
    const std::string message = error.what();
    CHECK(message.starts_with("study.toml:3: doe[1].at.piston_force_N = 1000000000: beyond what this diaphragm's piston force "
                              "reaches; allowed [0, "));
  }
  // When the study varies the diaphragm, each case checks its own reach instead; the point
  // is still evaluated at the study's parameters, which cannot reach it.
  try {
    CheckCaseOutputsAt(doe, spec, paper, {"diaphragm.normal_force_stiffness"});
    FAIL("no InputError for an operating point the study's parameters cannot reach");
  } catch (const InputError& error) {
    CHECK(std::string(error.what()).starts_with("study.toml:3: doe[1].at: the operating point cannot be evaluated at the study's "
                                                "parameters: "));
  }
  spec.at_variable = "motor_angle_rad";  // the default operating point and over-travel target
  spec.at_value = 36.0;
  CHECK_NOTHROW(CheckCaseOutputsAt(doe, spec, paper, {}));
  spec.at_value = 1e5;  // outside the lever's range (|theta| <= 1.5 rad: 3983 rad of motor angle)
  CHECK_THROWS_AS(CheckCaseOutputsAt(doe, spec, paper, {}), InputError);
  CHECK_NOTHROW(CheckCaseOutputsAt(doe, spec, paper, {"lever.slider_arm"}));  // checked per case there
}

TEST_CASE("ReadCaseOutputs refusals name file line and field", "[case_outputs_reader]") {
  CHECK(OutputsErrorOf("[doe]\noutputs = []\n") == "study.toml:2: doe[1].outputs: expected 1 to 64 output names");
  CHECK(OutputsErrorOf("[doe]\nname = \"x\"\n") == "study.toml:1: doe[1].outputs: expected 1 to 64 output names");
  CHECK(OutputsErrorOf("[doe]\noutputs = [\"aiding_force_N\", \"aiding_force_N\"]\n") ==
        "study.toml:2: doe[1].outputs[2]: 'aiding_force_N' is listed twice");
  CHECK(OutputsErrorOf("[doe]\noutputs = [\"slow.t90_s\"]\n") ==
        "study.toml:2: doe[1].outputs[1]: 'slow.t90_s' names scenario 'slow', which is not declared; scenarios: (none; declare "
        "scenarios = [{ name = ... }])");
  CHECK(OutputsErrorOf("[doe]\noutputs = [\"aiding_force_N\"]\nscenarios = [{ name = \"spare\" }]\n") ==
        "study.toml:3: doe[1].scenarios[1]: scenario 'spare' is used by no output; add e.g. \"spare.t90_s\" to outputs");
  CHECK(OutputsErrorOf("[doe]\noutputs = [\"s.t90_s\"]\nscenarios = [{ name = \"s\", step_time_s = 0.5, duration_s = 0.5 }]\n") ==
        "study.toml:3: doe[1].scenarios[1].step_time_s: 0.5 s must be less than duration_s = 0.5 s");
  CHECK(OutputsErrorOf("[doe]\noutputs = [\"s.t90_s\"]\nscenarios = [{ name = \"s\", duration_s = 0 }]\n") ==
        "study.toml:3: doe[1].scenarios[1].duration_s: 0 is out of range; allowed (0, 100] s");
  CHECK(OutputsErrorOf("[doe]\noutputs = [\"aiding_force_N\"]\ntarget_normal_force_N = 0\n") ==
        "study.toml:3: doe[1].target_normal_force_N: 0 is out of range; allowed (0, 100000] N");
  CHECK(OutputsErrorOf("[doe]\noutputs = [\"aiding_force_N\"]\nat = { normal_force_N = -1 }\n") ==
        "study.toml:3: doe[1].at.normal_force_N: -1 N is below 0; allowed [0, inf) N (a compressive force)");
  CHECK(OutputsErrorOf("[doe]\noutputs = [\"Bad Name.t90_s\"]\nscenarios = [{ name = \"Bad Name\" }]\n") ==
        "study.toml:3: doe[1].scenarios[1].name: 'Bad Name' is not a plain name; allowed: 1-40 characters a-z, 0-9, _");
  CHECK(OutputsErrorOf("[doe]\noutputs = [\"torque\"]\n").starts_with("study.toml:2: doe[1].outputs[1]: unknown output 'torque'; expected"));
}

}  // namespace studies_case_outputs_reader_test
