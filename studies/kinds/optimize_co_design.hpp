// The [[optimize]] section with problem = "co_design": Problem 3a, mechanism and
// controller designed together on the closed loop (optimize/co_design.hpp).
//   [[optimize]]
//   name = "co_design"
//   problem = "co_design"
//   solvers = ["slsqp", "ipopt"]           # the first is the result
//   aiding_spring = true                   # false: Fp = Ks = 0 (the no-spring twin)
//   power = "mechanical"                   # mechanical (Km i wm, default) | electrical (V i)
//   response_time_max_ms = 450.0           # t90 bound of every scenario
//   response_fraction = 0.9
//   overshoot_max = 0.02, settle_band = 0.02, settle_by_s = 0.6
//   step_time_s = 0.01, duration_s = 0.8, rk4_step_s = 1e-4
//   sample_interval_s = 1e-4               # trajectory and power epigraph samples
//   response_sample_interval_s = 1e-3      # Fn constraint samples (a multiple of the above)
//   travel_points = 41                     # grid of the mechanism constraints
//   [[optimize.variable]]  parameter = "spring.preload", lower = ..., upper = ...
//   [[optimize.variable]]  parameter = "limits.current_limit", lower = 2.0, upper = 8.0
//   [[optimize.variable]]  parameter = "controller.position_gain", lower = 1.0, upper = 40.0
//   [[optimize.scenario]]  diaphragm = "upward", target_normal_force_N = 3000.0
//   [[optimize.constraint]]  (as in Problem 1: imposed for every scenario's diaphragm)
//   name = "fail_safe", quantity = "fail_safe_margin_N", over = "travel", at_least = 50.0
// Writes summary.json, variables.csv, constraints.csv, history_<solver>.csv,
// convergence.{gp,png,svg}, scenarios.csv (t90, peak power, current, overshoot, energy per
// scenario, start vs optimum), mechanism.csv (quasi-static figures per diaphragm) and
// response.{csv,gp,png,svg} (Fn and motor power over time, start vs optimum).
// Part of the [[optimize]] kind (studies/kinds/optimize_section.cpp); its table is read by
// ReadCoDesignSpec (studies/kinds/optimize_spec.hpp), which [[pareto]] uses too.
#pragma once

#include <string>

#include "studies/io/json_fwd.hpp"
#include "studies/io/output_directory.hpp"
#include "studies/io/parameter_file.hpp"
#include "studies/kinds/optimize_spec.hpp"

namespace clutchopt {

/// Builds the problem, runs the solvers, writes the files under folder + "/".
Json RunCoDesignSection(const OptimizeSectionSpec& spec, const ResolvedParameters& params, const OutputDirectory& out,
                        const std::string& folder, const std::string& where);

}  // namespace clutchopt
