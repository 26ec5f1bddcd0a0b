// The 1st → 2nd clutch-to-clutch upshift (Liu et al. 2017, Figs. 12, 21, 22): the
// [[upshift]] section of a study file and the `clutchopt upshift` command share this spec.
//   [[upshift]]
//   name = "fig21"                        # output sub-folder
//   title = "1st -> 2nd at 25 % throttle"
//   friction_law = "smooth"               # clutch law (27), or "exact" (lock-up)
//   actuator_model = "dynamic"            # or "quasi-static"
//   saturation = "smooth"                 # controller saturations, or "exact"
//   time_step_s = 2e-5                    # RK4 step
//   control_period_s = 1e-3               # shift-controller (TCU) sample period
//   sample_period_s = 1e-3                # rows of upshift.csv
//   pre_shift_time_s = 0.1                # simulated before the shift command
//   post_shift_time_s = 0.25              # simulated after the end phase
//   end_on_slip = true                    # inertia phase ends at slip <= shift.lock_slip
//   shift_engine_speed = 261.8            # shift point [rad/s] (or shift_engine_speed_rpm = 2500)
//   driveline = { final_drive_damping = 1.0 }   # any DrivelineParams field (Table 4, be, bfd)
//   clutch = { slip_sharpness = 100 }           # any ClutchParams field (26)-(27)
//   engine = { throttle = 0.25 }                # any EngineParams field (23)
//   shift = { inertia_phase_duration = 0.6 }    # any ShiftParams field (Fig. 12)
//   motion = { position_gain = 40 }             # quasi-static actuator motion
//   controller = { position_gain = 8.0 }        # any ControllerParams field (dynamic actuator)
//   friction = { sliding_velocity_width = 1.0 } # any FrictionParams field (dynamic actuator)
//   end_stops = { upper_motor_angle = 47.0 }    # any EndStopParams field (dynamic actuator)
// The actuator of both clutches is the study's resolved parameter set (parameters_file,
// [parameters], --set). Output: upshift.csv (every signal, units in the names),
// summary.json (inputs, metrics, the paper's figures beside them), fig21.gp/.png/.svg
// (the seven panels of Fig. 21) and fig22.gp/.png/.svg (oncoming motor power with and
// without the aiding spring at the same normal-force commands).
#pragma once

#include "studies/kinds/section_kind.hpp"

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "model/upshift.hpp"
#include "studies/io/json_fwd.hpp"
#include "studies/io/output_directory.hpp"
#include "studies/io/parameter_file.hpp"

namespace clutchopt {

struct TomlContext;  // studies/io/toml_fields.hpp

/// Work and memory bounds of one upshift run (pre-shift time + shift phases + post-shift
/// time): RK4 steps (run time / time_step_s) and rows of upshift.csv (run time /
/// sample_period_s). The shipped runs take about 7e4 steps and 1.4e3 rows.
inline constexpr double kMaxUpshiftSteps = 2e7;
inline constexpr double kMaxUpshiftSamples = 200000;

struct UpshiftSpec {
  std::string name = "upshift";
  std::string title;
  UpshiftParams<double> params;
  UpshiftSettings settings;
  /// Where each non-default field was set ("file:line" or "--shift-set").
  std::map<std::string, std::string> origin;
};

/// Names "group.field" of every scalar the spec accepts, for messages and --help.
std::vector<std::string> UpshiftFieldNames();

/// Sets one field "group.field" (e.g. "driveline.shaft_stiffness", "engine.throttle",
/// "upshift.shift_engine_speed"); `where` prefixes messages ("file:12: upshift[1]."),
/// `origin` is recorded as where the field was set ("file:12", "--shift-set"). Throws
/// InputError naming where, the field and its allowed range (the model's field list, as a
/// setting: studies/io/setting_fields.hpp), "file:12: upshift[1].engine.throttle: 1.5 is out
/// of range; allowed [0, 1]"; in the flag's form, "OPTION: allowed [0, 1]", when `option`
/// (the assignment as typed, "--shift-set engine.throttle=1.5") is given.
void SetUpshiftField(UpshiftSpec& spec, const std::string& name, double value, const std::string& where,
                     const std::string& origin, const std::string& option = "");

/// Refuses (InputError, `where` before "shift.clamp_force = V N: ...") a clamp force
/// beyond what the clutches' diaphragm reaches within its valid travel
/// (MaxReachableNormalForce; both clutches use the actuator `actuator`): the closed clutch
/// would be held past the end of the diaphragm's data. Called before any work.
void CheckUpshiftReach(const UpshiftSpec& spec, const ActuatorParams<double>& actuator, const std::string& where);

/// Reads one [[upshift]] table; throws InputError with file, line and field.
UpshiftSpec ReadUpshiftSpec(const TomlContext& context);

/// Parses "group.field=value" from the command line (--shift-set) into the spec.
void ApplyUpshiftAssignment(UpshiftSpec& spec, const std::string& assignment);

/// Checks a `clutchopt upshift` option that sets run setting `key` (time_step_s, ...) against
/// the [[upshift]] key's range: "--step 0.001: allowed [1e-07, 0.0001] s".
void CheckUpshiftSetting(const char* key, double value, const std::string& option);

/// The place of one key in messages ("file:line: upshift[1]." of the key's own line), for
/// the checks between keys; empty function: `where` for every key.
using UpshiftKeyPlace = std::function<std::string(const std::string& key)>;

/// Checks the spec (ranges, settings); throws InputError with `where` in front, or with
/// `place_of(KEY)` for a rule that one key breaks (e.g. control_period_s < time_step_s).
void CheckUpshiftSpec(const UpshiftSpec& spec, const std::string& where, const UpshiftKeyPlace& place_of = {});

/// One upshift run: its samples and metrics (SI units) and its wall time.
struct UpshiftRun {
  UpshiftResult<double> result;
  double wall_time_s = 0.0;
};

/// Runs the shift with the actuator of `params`; writes nothing. Throws InputError when the
/// simulation fails or diverges (a non-finite metric or sample).
UpshiftRun ComputeUpshift(const UpshiftSpec& spec, const ResolvedParameters& params);

/// Writes upshift.csv, summary.json, fig21.* and fig22.* of `run` under prefix; returns the summary.
Json WriteUpshift(const UpshiftSpec& spec, const ResolvedParameters& params, const UpshiftRun& run,
                  const OutputDirectory& out, const std::string& prefix = "");

/// ComputeUpshift, then WriteUpshift.
Json RunUpshift(const UpshiftSpec& spec, const ResolvedParameters& params, const OutputDirectory& out,
                const std::string& prefix = "");

/// Runs `spec` into the folder `out_folder` (atomically committed) and prints the key
/// figures and the files written on stderr: the body of `clutchopt upshift` and of
/// `clutchopt simulate upshift` (the latter with the default spec).
/// `written_by` and `inputs` as for OutputDirectory (checked before the simulation runs).
void RunUpshiftIntoFolder(const UpshiftSpec& spec, const ResolvedParameters& params, const std::string& out_folder,
                          const std::string& written_by = "clutchopt upshift",
                          const std::vector<std::filesystem::path>& inputs = {});

/// The [[upshift]] kind for the study runner's table.
/// The simulated time of one run [s]: pre_shift_time_s + the four shift phases (their
/// durations in `shift`) + post_shift_time_s.
double UpshiftRunTime_s(const UpshiftSpec& spec);

/// The estimated work (section_work.hpp): one RK4 run of UpshiftRunTime_s at time_step_s
/// (steps) plus its rows at sample_period_s.
SectionWork EstimateUpshiftWork(const UpshiftSpec& spec);

StudySectionKind UpshiftSectionKind();

}  // namespace clutchopt
