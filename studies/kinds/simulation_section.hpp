// Closed-loop simulations (Liu et al. 2017, Figs. 14-20): the [[simulation]] section of a
// study file and the `clutchopt simulate` command share this spec.
//   [[simulation]]
//   name = "fig14"                       # output sub-folder
//   title = "36 rad step, upward diaphragm"
//   duration_s = 2.0
//   sample_interval_s = 1e-3
//   setpoint = "motor_angle_rad"         # or "normal_force_N", "piston_travel_m"
//   initial_setpoint = 0.0
//   steps = [ { time_s = 1.0, value = 36.0 } ]
//   disturbances = [ { time_s = 6.0, value = 15.0 } ]     # N at the piston, + engaging
//   integrator = "cvode"                 # or "rk4"
//   step_s = 5e-5                        # rk4 step
//   relative_tolerance = 1e-8            # cvode
//   absolute_tolerance = 1e-10           # cvode
//   friction_law = "smooth"              # or "stick-slip", "frictionless"
//   saturation = "smooth"                # or "exact"
//   controller = { position_gain = 8.0 } # any ControllerParams field
//   friction = { sliding_velocity_width = 1.0 }            # any FrictionParams field
//   end_stops = { upper_motor_angle = 47.0 }               # any EndStopParams field
//   variants = [ { label = "with spring" },
//                { label = "without spring", without_spring = true },
//                { label = "existing", actuator = "existing", diaphragm = "downward" } ]
// Each variant is one run on the same scenario; a variant may set actuator
// ("force-aided" or "existing"), diaphragm ("upward", "downward"; its laws replace the study's,
// keeping the diaphragm.* values the user set: studies/io/section_diaphragm.hpp),
// without_spring (force-aided: Fp = Ks = 0) and friction_law.
// Output: trajectory_<label>.csv per variant (time_s, every output and state with units),
// summary.json (metrics per manoeuvre and per disturbance), response.gp/.png/.svg
// (Fn, piston travel, current, motor torque over time, all variants overlaid).
#pragma once

#include "studies/kinds/section_kind.hpp"

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "model/actuator_dynamics.hpp"
#include "model/controller.hpp"
#include "simulate/adaptive.hpp"
#include "simulate/scenario.hpp"
#include "studies/io/json_fwd.hpp"
#include "studies/io/output_directory.hpp"
#include "studies/io/parameter_file.hpp"

namespace clutchopt {

struct TomlContext;  // studies/io/toml_fields.hpp

enum class ActuatorKind { force_aided, existing };

struct SimulationVariant {
  std::string label = "run";
  ActuatorKind actuator = ActuatorKind::force_aided;
  std::optional<std::string> diaphragm;  ///< its laws replace the study's diaphragm's when set (the user's diaphragm.* values kept)
  bool without_spring = false;
  std::optional<FrictionLaw> friction_law;
};

struct SimulationSpec {
  std::string name = "simulation";
  std::string title;
  Scenario scenario;
  std::string integrator = "cvode";  ///< "cvode" or "rk4"
  double step_s = 5e-5;
  AdaptiveOptions adaptive;
  FrictionLaw friction_law = FrictionLaw::smooth;
  SaturationModel saturation = SaturationModel::smooth;
  ControllerParams<double> controller;
  DynamicsParams<double> dynamics;
  std::vector<SimulationVariant> variants{SimulationVariant{}};
};

/// Work and memory bounds of one simulation variant, checked before it runs: samples
/// (duration_s / sample_interval_s; each keeps every output and state, ~0.4 kB, and a
/// CSV row of ~0.6 kB, so 200000 samples are ~0.2 GB of trajectory in memory and on disk)
/// and RK4 steps (duration_s / step_s). These are the limits a user meets (docs/reliability.md,
/// bounded work): they are checked before the integrators' own, wider bound on any caller's
/// scenario (kMaxScenarioSamples, simulate/scenario.hpp).
inline constexpr double kMaxSimulationSamples = 200000;
inline constexpr double kMaxRk4Steps = 5e7;
static_assert(kMaxSimulationSamples <= kMaxScenarioSamples, "the section's bound is the one a study meets");

/// Throws InputError "WHERE(FIELD)FIELD: ..." when the spec exceeds the bounds above;
/// `where(key)` is e.g. "study.toml:12: simulation[1]." with the line of `key` in the file, or
/// "--step: scenario step: " on the command line.
void CheckSimulationBounds(const SimulationSpec& spec, const std::function<std::string(const char* key)>& where);

/// Throws InputError "`option` VALUE: allowed RANGE" when `value` lies outside the range of
/// the [[simulation]] setting `key` (e.g. "step_s"): `clutchopt simulate --step` checks its
/// options against the section's one field list.
void CheckSimulationSetting(const char* key, double value, const std::string& option);

/// Reads one [[simulation]] table; throws InputError with file, line, field and range.
SimulationSpec ReadSimulationSpec(const TomlContext& context);

/// Names of the built-in scenarios of `clutchopt simulate`.
std::vector<std::string> BuiltinScenarioNames();

/// A built-in scenario: "step" (36 rad at 1 s, 2 s), "engagement" (0 → 1000 → 3000 N,
/// then 0 N; with and without spring), "disturbance" (hold 1.6 mm, 15 N at 6 s, 10 s;
/// force-aided and existing). Throws InputError for an unknown name.
SimulationSpec BuiltinScenario(const std::string& name);

/// One variant's run: what it ran on and its trajectory (SI units).
struct VariantRun {
  SimulationVariant variant;
  ActuatorParams<double> params;    ///< the study's parameters with the variant's changes
  std::string diaphragm;            ///< the diaphragm's name
  FrictionLaw friction_law = FrictionLaw::smooth;
  Trajectory<double> trajectory;
  double energy_balance_residual_J = 0.0;  ///< NaN for the existing actuator (not computed)
  double wall_time_s = 0.0;
};

/// Runs every variant; writes nothing. Throws InputError when a variant's parameters are
/// invalid or its solution diverges, std::runtime_error when the integrator gives up.
std::vector<VariantRun> ComputeSimulation(const SimulationSpec& spec, const ResolvedParameters& params);

/// The summary.json of `runs` (metrics per variant, manoeuvre and disturbance, the
/// scenario, integrator, controller, parameters) but its "files"; trajectory files are
/// named under `prefix`. Writes nothing.
Json SimulationSummary(const SimulationSpec& spec, const ResolvedParameters& params, const std::vector<VariantRun>& runs,
                       const std::string& prefix = "");

/// Writes the trajectories, metrics, plot and summary of `runs` under `prefix` into `out`
/// (not committed) and returns the summary.
Json WriteSimulation(const SimulationSpec& spec, const ResolvedParameters& params, const std::vector<VariantRun>& runs,
                     const OutputDirectory& out, const std::string& prefix = "");

/// ComputeSimulation, then WriteSimulation.
Json RunSimulation(const SimulationSpec& spec, const ResolvedParameters& params, const OutputDirectory& out,
                   const std::string& prefix = "");

/// The [[simulation]] kind for the study runner's table.
/// The estimated work (section_work.hpp): per variant one simulation, SimulationWork
/// (simulate/work_estimate.hpp: RK4 duration_s / step_s steps, or CVODE's estimated steps,
/// plus the samples).
SectionWork EstimateSimulationWork(const SimulationSpec& spec);

StudySectionKind SimulationSectionKind();

}  // namespace clutchopt
