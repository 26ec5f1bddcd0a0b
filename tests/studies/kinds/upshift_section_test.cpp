// The [[upshift]] study section: keys reach the model, bad input is refused with file,
// line, field and allowed range, and a failed study writes nothing.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "studies/io/input_error.hpp"
#include "studies/study_runner.hpp"
#include "studies/io/toml_fields.hpp"
#include "studies/kinds/upshift_section.hpp"
#include "tests/support/range_edges.hpp"
#include "tests/support/temporary_directory.hpp"

namespace driveline_upshift_section_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;
using Catch::Contains;

namespace {

UpshiftSpec Read(const std::string& text, const std::string& file = "study.toml") {
  const toml::table root = toml::parse(text, file);
  const toml::array& sections = *root["upshift"].as_array();
  const TomlContext context{*sections[0].as_table(), file, "upshift[1]"};
  return ReadUpshiftSpec(context);
}

}  // namespace

TEST_CASE("[[upshift]] keys set the model fields and remember where", "[upshift][study]") {
  const UpshiftSpec spec = Read(
      "[[upshift]]\nname = \"a\"\nfriction_law = \"exact\"\nactuator_model = \"quasi-static\"\n"
      "shift_engine_speed_rpm = 3000\nengine = { throttle = 0.4 }\ndriveline = { shaft_stiffness = 20000 }\n"
      "controller = { position_gain = 6.0 }\n");
  CHECK(spec.name == "a");
  CHECK(spec.settings.friction_law == ClutchFrictionLaw::exact);
  CHECK(spec.settings.actuator_model == ActuatorModel::quasi_static);
  CHECK(spec.params.shift_engine_speed == Approx(3000 * kRadPerSecondPerRpm));
  CHECK(spec.params.engine.throttle == 0.4);
  CHECK(spec.params.driveline.shaft_stiffness == 20000.0);
  CHECK(spec.params.controller.position_gain == 6.0);
  CHECK(spec.origin.at("driveline.shaft_stiffness") == "study.toml:7");
  // Every name the section accepts is unique.
  auto names = UpshiftFieldNames();
  std::sort(names.begin(), names.end());
  CHECK(std::adjacent_find(names.begin(), names.end()) == names.end());
}

TEST_CASE("bad [[upshift]] input names file and line and field and range", "[upshift][study]") {
  CHECK_THROWS_WITH(Read("[[upshift]]\nname = \"a\"\nengine = { throttle = 1.5 }\n"),
                    Contains("study.toml:3:") && Contains("engine.throttle") && Contains("[0, 1]"));
  CHECK_THROWS_WITH(Read("[[upshift]]\nname = \"a\"\nengine = { throtle = 0.5 }\n"),
                    Contains("study.toml:3:") && Contains("engine.throtle") && Contains("unknown"));
  CHECK_THROWS_WITH(Read("[[upshift]]\nname = \"a\"\nfriction_law = \"coulomb\"\n"),
                    Contains("study.toml:3:") && Contains("friction_law") && Contains("smooth or exact"));
  CHECK_THROWS_WITH(Read("[[upshift]]\nname = \"a\"\ntime_step_s = 1e-3\n"),
                    Contains("time_step_s") && Contains("[1e-07, 0.0001] s"));
  CHECK_THROWS_WITH(Read("[[upshift]]\nname = \"a\"\nshift_engine_speed_rpm = 1200\n"),
                    Contains("shift_engine_speed") && Contains("below engine.idle_speed"));
  CHECK_THROWS_WITH(Read("[[upshift]]\nname = \"a\"\nspeed = 3\n"), Contains("study.toml:3:") && Contains("unknown key"));
  UpshiftSpec spec;
  CHECK_THROWS_WITH(ApplyUpshiftAssignment(spec, "clutch.static_friction=5"), "--shift-set clutch.static_friction=5: allowed [1e-06, 2]");
  CHECK_THROWS_AS(ApplyUpshiftAssignment(spec, "engine.throttle"), InputError);
}

TEST_CASE("a study with a bad [[upshift]] section writes nothing", "[upshift][study]") {
  const testing::TemporaryDirectory scratch("upshift_section_test");
  const std::filesystem::path& folder = scratch.path();
  const auto study = folder / "bad.toml";
  std::ofstream(study) << "name = \"bad\"\n[[upshift]]\nname = \"a\"\nshift = { clamp_force = -1 }\n";
  StudyOptions options;
  options.study_file = study.string();
  options.out = (folder / "out").string();
  CHECK_THROWS_WITH(RunStudy(options), Contains("bad.toml:4:") && Contains("shift.clamp_force"));
  CHECK_FALSE(std::filesystem::exists(folder / "out"));
}

TEST_CASE("each [[upshift]] run setting is refused just outside each end of its range and accepted just inside", "[upshift][study]") {
  // The ranges as the section's documentation gives them, written here independently:
  // no table, key, just below, lower end (or "" when the lower end is a cross-field rule),
  // upper end, just above, the allowed text.
  const clutchopt::testing::RangeEdges ranges[] = {
      {"", "time_step_s", "9.9999999e-08", "1e-07", "0.0001", "0.000100000001", "[1e-07, 0.0001] s"},
      {"", "control_period_s", "0", "2e-05", "0.1", "0.100000001", "(0, 0.1] s"},
      {"", "sample_period_s", "0", "2e-05", "0.1", "0.100000001", "(0, 0.1] s"},
      {"", "pre_shift_time_s", "-1e-09", "0", "10", "10.000000001", "[0, 10] s"},
      {"", "post_shift_time_s", "-1e-09", "0", "10", "10.000000001", "[0, 10] s"},
  };
  for (const clutchopt::testing::RangeEdges& range : ranges) {
    CAPTURE(range.key);
    const auto section = [&](const std::string& value) { return "[[upshift]]\nname = \"a\"\n" + std::string(range.key) + " = " + value + "\n"; };
    for (const char* outside : {range.below, range.above})
      CHECK_THROWS_WITH(Read(section(outside)), std::string("study.toml:3: upshift[1].") + range.key + ": " + outside +
                                                    " is out of range; allowed " + range.allowed);
    CHECK_NOTHROW(Read(section(range.upper)));
    if (range.lower[0] != '\0') CHECK_NOTHROW(Read(section(range.lower)));
  }
  // Both periods at least time_step_s (cross-field).
  CHECK_THROWS_WITH(Read("[[upshift]]\nname = \"a\"\ncontrol_period_s = 1e-5\n"),
                    Contains("upshift[1].control_period_s: 1e-05 is out of range; allowed [time_step_s, 0.1] s"));
  // `clutchopt upshift`'s options (no file): the same ranges through CheckUpshiftSpec.
  UpshiftSpec spec;
  spec.settings.post_shift_time = 11.0;
  CHECK_THROWS_WITH(CheckUpshiftSpec(spec, "--"), "--post_shift_time_s: 11 is out of range; allowed [0, 10] s");
  spec.settings.post_shift_time = 10.0;
  CHECK_NOTHROW(CheckUpshiftSpec(spec, "--"));
}

TEST_CASE("[[upshift]] shift point from one field list: rad/s or rpm, the model's range, each end", "[upshift][study]") {
  const std::string head = "[[upshift]]\nname = \"a\"\n";
  auto message = [&](const std::string& line) {
    try {
      Read(head + line);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string();
  };
  // [1, 700] rad/s (model/upshift.hpp): the upper end accepted, just above refused.
  CHECK(Read(head + "shift_engine_speed = 700\n").params.shift_engine_speed == 700.0);
  CHECK(Read(head + "shift_engine_speed = 700\n").origin.at("upshift.shift_engine_speed") == "study.toml:3");
  CHECK(message("shift_engine_speed = 700.001\n") == "study.toml:3: upshift[1].shift_engine_speed: 700.001 is out of range; allowed [1, 700] rad/s");
  CHECK(message("shift_engine_speed = 0.999\n") == "study.toml:3: upshift[1].shift_engine_speed: 0.999 is out of range; allowed [1, 700] rad/s");
  // The lower end is in range but refused by the cross-field rule (the 2nd gear drops the
  // engine below idle), not by the range; at the key's line, not the section's.
  CHECK(message("shift_engine_speed = 1\n").find("study.toml:3: upshift[1].shift_engine_speed: 1 rad/s drops the engine to") == 0);
  // The same range in rpm (30/pi rpm per rad/s: [9.549..., 6684.5...] rpm).
  CHECK(Read(head + "shift_engine_speed_rpm = 6684\n").params.shift_engine_speed == Approx(6684 * 3.14159265358979323846 / 30));
  CHECK(Read(head + "shift_engine_speed_rpm = 6684\n").origin.at("upshift.shift_engine_speed") == "study.toml:3");
  CHECK_THAT(message("shift_engine_speed_rpm = 6685\n"),
             Catch::StartsWith("study.toml:3: upshift[1].shift_engine_speed_rpm: 6685 is out of range; allowed [9.549296585513") &&
                 Catch::Contains(", 6684.50760985") && Catch::EndsWith("] rpm"));
  CHECK_THAT(message("shift_engine_speed_rpm = 9.5\n"),
             Catch::StartsWith("study.toml:3: upshift[1].shift_engine_speed_rpm: 9.5 is out of range; allowed [9.549296585513"));
  CHECK(message("shift_engine_speed = 300\nshift_engine_speed_rpm = 3000\n") ==
        "study.toml:4: upshift[1].shift_engine_speed_rpm: give shift_engine_speed or shift_engine_speed_rpm, not both");
  CHECK(message("shift_engine_speed = \"fast\"\n") == "study.toml:3: upshift[1].shift_engine_speed: expected a number");
}

TEST_CASE("[[upshift]] model fields and --shift-set share one range: each end accepted, just outside refused", "[upshift][study]") {
  // Ranges as model/engine_map.hpp, model/clutch_torque.hpp and model/upshift.hpp give them,
  // written here independently: table, key, just below, lower end, upper end, just above, allowed.
  const clutchopt::testing::RangeEdges ranges[] = {
      {"engine", "throttle", "-1e-09", "0", "1", "1.000000001", "[0, 1]"},
      {"engine", "idle_speed", "-1e-09", "0", "300", "300.000001", "[0, 300] rad/s"},
      {"clutch", "static_friction", "9.99e-07", "1e-06", "2", "2.000001", "[1e-06, 2]"},
      {"driveline", "shaft_stiffness", "9.99e-07", "1e-06", "10000000", "10000000.1", "[1e-06, 10000000] N*m/rad"},
  };
  for (const clutchopt::testing::RangeEdges& range : ranges) {
    const std::string field = std::string(range.table) + "." + range.key;
    CAPTURE(field);
    // The study file: the table's line, the section's path, the field, the allowed range.
    for (const char* outside : {range.below, range.above}) {
      const std::string text = "[[upshift]]\nname = \"a\"\n" + std::string(range.table) + " = { " + range.key + " = " + outside + " }\n";
      CHECK_THROWS_WITH(Read(text), "study.toml:3: upshift[1]." + field + ": " + outside + " is out of range; allowed " + range.allowed);
    }
    // The flag: the same range, in the flag's form.
    for (const char* outside : {range.below, range.above}) {
      UpshiftSpec spec;
      CHECK_THROWS_WITH(ApplyUpshiftAssignment(spec, field + "=" + outside),
                        "--shift-set " + field + "=" + outside + ": allowed " + range.allowed);
    }
    // Each end accepted by both (the range check; cross-field rules come after, in CheckUpshiftSpec).
    for (const char* end : {range.lower, range.upper}) {
      UpshiftSpec from_flag, from_file;
      CHECK_NOTHROW(ApplyUpshiftAssignment(from_flag, field + "=" + end));
      CHECK_NOTHROW(SetUpshiftField(from_file, field, std::stod(end), "study.toml:3: upshift[1].", "study.toml:3"));
      CHECK(from_flag.origin.at(field) == "--shift-set");
      CHECK(from_file.origin.at(field) == "study.toml:3");
    }
  }
  // A whole section at both ends of the throttle.
  CHECK(Read("[[upshift]]\nname = \"a\"\nengine = { throttle = 1 }\n").params.engine.throttle == 1.0);
  CHECK(Read("[[upshift]]\nname = \"a\"\nengine = { throttle = 0 }\n").params.engine.throttle == 0.0);
  // The shift point: the study key and the flag refuse 700.001 rad/s with the same [1, 700].
  UpshiftSpec spec;
  CHECK_THROWS_WITH(ApplyUpshiftAssignment(spec, "upshift.shift_engine_speed=700.001"),
                    "--shift-set upshift.shift_engine_speed=700.001: allowed [1, 700] rad/s");
  CHECK_NOTHROW(ApplyUpshiftAssignment(spec, "upshift.shift_engine_speed=700"));
  CHECK(spec.params.shift_engine_speed == 700.0);
}

TEST_CASE("clutchopt upshift --step and the time_step_s key share one range", "[upshift][study]") {
  // [1e-07, 0.0001] s, as the section's documentation gives it.
  CHECK_THROWS_WITH(CheckUpshiftSetting("time_step_s", 1e-3, "--step"), "--step 0.001: allowed [1e-07, 0.0001] s");
  CHECK_THROWS_WITH(CheckUpshiftSetting("time_step_s", 9.9999999e-08, "--step"), "--step 9.9999999e-08: allowed [1e-07, 0.0001] s");
  CHECK_NOTHROW(CheckUpshiftSetting("time_step_s", 1e-7, "--step"));
  CHECK_NOTHROW(CheckUpshiftSetting("time_step_s", 1e-4, "--step"));
  CHECK_THROWS_WITH(Read("[[upshift]]\nname = \"a\"\ntime_step_s = 0.001\n"),
                    "study.toml:3: upshift[1].time_step_s: 0.001 is out of range; allowed [1e-07, 0.0001] s");
  CHECK_THROWS_AS(CheckUpshiftSetting("no_such_setting", 1.0, "--x"), std::logic_error);
}

}  // namespace driveline_upshift_section_test
