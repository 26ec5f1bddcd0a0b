// Tests of the [[simulation]] study section (studies/simulation_section.*): every bad
// input gives one InputError naming file, line and field; a good section runs and writes
// its CSV (units in every column), summary.json with metrics, and the plot script.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "model/quasi_static.hpp"
#include "studies/io/input_error.hpp"
#include "studies/io/json.hpp"
#include "studies/kinds/simulation_section.hpp"
#include "studies/io/text.hpp"
#include "studies/io/toml_fields.hpp"
#include "tests/support/exact_number_text.hpp"
#include "tests/support/input_error_of.hpp"
#include "tests/support/range_edges.hpp"
#include "tests/support/study_section.hpp"
#include "tests/support/temporary_directory.hpp"

namespace simulate_study_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

namespace {

std::string ErrorOf(const std::string& text) {
  const clutchopt::testing::StudySection section(text);
  return clutchopt::testing::InputErrorOf([&] { ReadSimulationSpec(section.Context("simulation")); });
}

// The unit suffixes the simulation writes in CSV column names (SI; "per" or "_" for a
// quotient or product, as the column writers spell "rad/s", "rad*s", "A*s"; "1" for a
// dimensionless quantity). Listed here, not taken from the code under test.
bool HasUnitSuffix(const std::string& column) {
  static const char* const units[] = {"s", "rad", "rad_per_s", "rad_s", "A", "A_s", "V", "N", "Nm", "W", "J", "m", "1"};
  for (const char* unit : units) {
    const std::string suffix = std::string("_") + unit;
    if (column.size() > suffix.size() && column.compare(column.size() - suffix.size(), suffix.size(), suffix) == 0) return true;
  }
  return false;
}

}  // namespace

TEST_CASE("bad [[simulation]] input names file and line and field and range", "[study]") {
  const std::string head = "[[simulation]]\nname = \"x\"\n";
  CHECK(ErrorOf(head + "step_s = 1.0\n") == "study.toml:3: simulation[1].step_s: 1 is out of range; allowed [1e-08, 0.001] s");
  CHECK(ErrorOf(head + "controller = { position_gain = -1.0 }\n") == "study.toml:3: simulation[1].controller.position_gain: -1 is out of range; allowed [1e-09, 10000] A/rad");
  CHECK(ErrorOf(head + "controller = { position_gian = 1.0 }\n").find("simulation[1].controller.position_gian: unknown key; expected one of: position_gain") != std::string::npos);
  CHECK(ErrorOf(head + "integrator = \"euler\"\n") == "study.toml:3: simulation[1].integrator: 'euler'; expected cvode or rk4");
  CHECK(ErrorOf(head + "steps = [ { time_s = 5.0, value = 1.0 } ]\n").find("simulation[1].setpoints: event time 5") != std::string::npos);
  CHECK(ErrorOf(head + "setpoint = \"force\"\n") ==
        "study.toml:3: simulation[1].setpoint: 'force'; expected motor_angle_rad, normal_force_N or piston_travel_m");
  CHECK(ErrorOf(head + "saturation = \"hard\"\n") == "study.toml:3: simulation[1].saturation: 'hard'; expected smooth or exact");
  CHECK(ErrorOf(head + "friction_law = \"dry\"\n") ==
        "study.toml:3: simulation[1].friction_law: 'dry'; expected smooth, stick-slip or frictionless");
  CHECK(ErrorOf(head + "variants = [ { diaphragm = \"flat\" } ]\n") ==
        "study.toml:3: simulation[1].variants[1].diaphragm: 'flat'; expected upward or downward");
  CHECK(ErrorOf(head + "steps = [ { time_s = 0.5 } ]\n") == "study.toml:3: simulation[1].steps[1].value: missing; a number is required");
  CHECK(ErrorOf("[[simulation]]\nduration_s = 1.0\n") == "study.toml:1: simulation[1].name: missing; a string is required");
  CHECK(ErrorOf(head + "variants = [ { label = \"a\", actuator = \"other\" } ]\n").find("simulation[1].variants[1].actuator: 'other'") != std::string::npos);
  CHECK(ErrorOf(head + "variants = [ { label = \"a\" }, { label = \"a\" } ]\n").find("simulation[1].variants[2].label: 'a' is used twice") != std::string::npos);
  CHECK(ErrorOf(head + "colour = 1\n").find("study.toml:3: simulation[1].colour: unknown key") == 0);
  CHECK(ErrorOf(head + "duration_s = 1.0\n") == "");
  // The built-in scenarios of `clutchopt simulate`, and an unknown name.
  for (const auto& name : BuiltinScenarioNames()) CHECK_NOTHROW(CheckScenario(BuiltinScenario(name).scenario));
  CHECK_THROWS_WITH(BuiltinScenario("stepp"), Catch::Contains("unknown scenario 'stepp'; expected one of: step, engagement, disturbance"));
}

TEST_CASE("each numeric [[simulation]] setting is refused just outside each end of its range and accepted just inside", "[study]") {
  // The ranges, written here from the section's documented limits (not read from the code):
  // key, lower, upper, open lower end, unit.
  struct Range {
    const char* key;
    double lower, upper;
    bool open_lower;
    const char* unit;
    const char* lower_text;
    const char* upper_text;
  };
  const Range ranges[] = {
      {"duration_s", 0.0, 1e4, true, " s", "0", "10000"},
      {"sample_interval_s", 0.0, 1e4, true, " s", "0", "10000"},
      {"initial_setpoint", -1e5, 1e5, false, "", "-100000", "100000"},
      {"initial_disturbance_N", -1e5, 1e5, false, " N", "-100000", "100000"},
      {"initial_motor_angle_rad", -1e3, 1e3, false, " rad", "-1000", "1000"},
      {"step_s", 1e-8, 1e-3, false, " s", "1e-08", "0.001"},
      {"relative_tolerance", 1e-14, 1e-2, false, "", "1e-14", "0.01"},
      {"absolute_tolerance", 1e-16, 1.0, false, "", "1e-16", "1"},
  };
  const auto text = clutchopt::testing::ExactNumberText;
  for (const Range& range : ranges) {
    CAPTURE(range.key);
    const bool is_duration = std::string(range.key) == "duration_s";
    const bool is_interval = std::string(range.key) == "sample_interval_s";
    // The setting on line 3; `rest` after it (a duration or sample interval that lets the
    // value through the cross-field rules).
    const auto section = [&](double value, const std::string& rest) {
      return std::string("[[simulation]]\nname = \"x\"\n") + range.key + " = " + text(value) + "\n" + rest;
    };
    const std::string short_duration = is_duration || is_interval ? "" : "duration_s = 1.0\n";
    const std::string allowed = std::string(range.open_lower ? "(" : "[") + range.lower_text + ", " + range.upper_text + "]" + range.unit;
    // Just outside: the open end itself, or a relative 1e-9 beyond a closed end.
    const double below = range.open_lower ? range.lower : range.lower - std::max(std::abs(range.lower), 1e-300) * 1e-9;
    const double above = range.upper * (1 + 1e-9);
    for (const double outside : {below, above}) {
      const std::string error = ErrorOf(section(outside, short_duration));
      CHECK(error.find(std::string("study.toml:3: simulation[1].") + range.key + ": ") == 0);
      CHECK(error.find(" is out of range; allowed " + allowed) != std::string::npos);
      CHECK(error.size() == error.find(allowed) + allowed.size());
    }
    // Just inside each end (the open end: a relative 1e-9 of the upper end above it).
    const double low_inside = range.open_lower ? range.upper * 1e-9 : range.lower;
    const std::string rest_upper = is_duration ? "sample_interval_s = 10000.0\n" : is_interval ? "duration_s = 10000.0\n" : short_duration;
    const std::string rest_lower = is_duration ? "sample_interval_s = " + text(low_inside) + "\n" : is_interval ? "duration_s = 1.0\n" : short_duration;
    CHECK(ErrorOf(section(range.upper, rest_upper)) == "");
    CHECK(ErrorOf(section(low_inside, rest_lower)) == "");
  }
  // The smallest sample interval is bounded by the sample count (a cross-field rule), not its range.
  CHECK(ErrorOf("[[simulation]]\nname = \"x\"\nduration_s = 1.0\nsample_interval_s = 1e-6\n")
            .find("simulation[1].sample_interval_s: duration_s / sample_interval_s = 1 / 1e-06") != std::string::npos);
  // `clutchopt simulate --step/--rtol` are checked against the same ranges.
  CHECK_THROWS_WITH(CheckSimulationSetting("step_s", 1.001e-3, "--step"), "--step 0.001001: allowed [1e-08, 0.001] s");
  CHECK_THROWS_WITH(CheckSimulationSetting("relative_tolerance", 0.99e-14, "--rtol"), "--rtol 9.9e-15: allowed [1e-14, 0.01]");
  CHECK_NOTHROW(CheckSimulationSetting("step_s", 1e-3, "--step"));
  CHECK_NOTHROW(CheckSimulationSetting("relative_tolerance", 1e-14, "--rtol"));
  // sample_interval_s above the duration: CheckScenario's cross-field rule.
  CHECK(ErrorOf("[[simulation]]\nname = \"x\"\nduration_s = 1.0\nsample_interval_s = 2.0\n")
            .find("simulation[1].sample_interval_s: must be in (0, duration_s]") != std::string::npos);
}

TEST_CASE("[[simulation]] controller, friction and end_stops tables from the model's field lists: each end accepted, just outside refused", "[study]") {
  const std::string head = "[[simulation]]\nname = \"x\"\nduration_s = 1.0\n";
  // The model's ranges (model/controller.hpp, model/screw_friction.hpp,
  // model/actuator_dynamics.hpp), written out here.
  const clutchopt::testing::RangeEdges ranges[] = {
      {"controller", "position_gain", "0.99e-9", "1e-9", "1e4", "10000.01", "[1e-09, 10000] A/rad"},
      {"controller", "position_derivative_time", "-1e-12", "0.0", "10.0", "10.000001", "[0, 10] s"},
      {"friction", "stick_velocity_window", "0.0", "1e-12", "100.0", "100.0001", "[1e-12, 100] rad/s"},
      {"friction", "force_sign_width", "-1.0", "1e-9", "1e4", "1e5", "[1e-09, 10000] N"},
      {"end_stops", "stiffness", "-1.0", "0.0", "1e6", "1.000001e6", "[0, 1000000] N*m/rad"},
      {"end_stops", "contact_width", "0.0", "1e-9", "10.0", "10.5", "[1e-09, 10] rad"},
  };
  for (const clutchopt::testing::RangeEdges& range : ranges) {
    CAPTURE(range.table, range.key);
    const auto line = [&](const char* value) { return head + range.table + " = { " + range.key + " = " + value + " }\n"; };
    CHECK(ErrorOf(line(range.lower)) == "");
    CHECK(ErrorOf(line(range.upper)) == "");
    for (const char* outside : {range.below, range.above})
      CHECK(ErrorOf(line(outside)) == "study.toml:4: simulation[1]." + std::string(range.table) + "." + range.key + ": " +
                                         FormatNumber(std::stod(outside)) + " is out of range; allowed " + range.allowed);
  }
  // The end stops' order: a cross-field rule after the reading.
  CHECK(ErrorOf(head + "end_stops = { lower_motor_angle = 5.0, upper_motor_angle = 4.0 }\n") ==
        "study.toml:4: simulation[1].end_stops.lower_motor_angle: must be below upper_motor_angle");
  CHECK(ErrorOf(head + "friction = { stick_window = 1.0 }\n") ==
        "study.toml:4: simulation[1].friction.stick_window: unknown key; expected one of: sliding_velocity_width, static_bump_width, "
        "force_sign_width, stick_velocity_window");
}

TEST_CASE("a [[simulation]] section writes CSV with units and summary with metrics and plot script", "[study]") {
  const testing::TemporaryDirectory scratch("simulation_section_test");
  const std::filesystem::path folder = scratch / "out";
  SimulationSpec spec = BuiltinScenario("step");
  spec.scenario.duration_s = 4.0;
  spec.scenario.setpoints = {{0.2, 36.0}};
  ResolvedParameters params;
  Json summary;
  {
    OutputDirectory out(folder);
    summary = RunSimulation(spec, params, out);
    out.Commit();
  }
  REQUIRE(std::filesystem::exists(folder / "trajectory_with_spring.csv"));
  REQUIRE(std::filesystem::exists(folder / "response.gp"));
  std::ifstream csv(folder / "trajectory_with_spring.csv");
  std::string header;
  std::getline(csv, header);
  std::stringstream columns(header);
  int column_count = 0;
  for (std::string column; std::getline(columns, column, ',');) {
    INFO(column);
    CHECK(HasUnitSuffix(column));  // every column ends in _UNIT, a unit the simulation writes
    ++column_count;
  }
  CHECK(column_count > 10);
  CHECK_FALSE(HasUnitSuffix("motor_angle"));  // an underscore alone is not a unit
  CHECK_FALSE(HasUnitSuffix("_N"));
  const Json& with = summary["variants"][0];
  const Json& without = summary["variants"][1];
  CHECK(with["manoeuvres"][0]["t90_s"].get<double>() > 0.2);  // the published motor cannot do 160 ms
  // After settling, the holding torque is the quasi-static frictionless one (smooth
  // friction vanishes at rest), with and without the spring; the spring saves ~Fseq/Fc.
  const double lever_angle = LeverAngleFromMotorAngle(params.params.lever, ScrewTravelPerRadian(params.params.screw), 36.0);
  const QuasiStaticPoint<double> q = EvaluateQuasiStatic(params.params, lever_angle);
  ActuatorParams<double> no_spring = params.params;
  no_spring.spring.preload = 0.0, no_spring.spring.stiffness = 0.0;
  const QuasiStaticPoint<double> q0 = EvaluateQuasiStatic(no_spring, lever_angle);
  CHECK(with["manoeuvres"][0]["holding_motor_torque_Nm"].get<double>() == Approx(q.motor_torque_frictionless).epsilon(0.02));
  CHECK(without["manoeuvres"][0]["holding_motor_torque_Nm"].get<double>() == Approx(q0.motor_torque_frictionless).epsilon(0.02));
  CHECK(q.torque_saving > 0.25);
  CHECK(std::abs(with["energy_balance_residual_J"].get<double>()) < 1e-5 * with["electrical_energy_J"].get<double>());
}

TEST_CASE("an unreachable target is one InputError and nothing is written", "[study]") {
  const testing::TemporaryDirectory scratch("simulate_study_fail");
  const std::filesystem::path folder = scratch / "out";
  SimulationSpec spec = BuiltinScenario("engagement");
  spec.scenario.setpoints = {{0.5, 1e7}};  // far beyond the diaphragm's range
  ResolvedParameters params;
  bool thrown = false;
  try {
    OutputDirectory out(folder);
    RunSimulation(spec, params, out);
    out.Commit();
  } catch (const InputError& error) {
    thrown = true;
    CHECK(std::string(error.what()).find("variant 'with spring'") != std::string::npos);
  }
  CHECK(thrown);
  CHECK_FALSE(std::filesystem::exists(folder));
}

}  // namespace simulate_study_test
