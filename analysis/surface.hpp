// Two-variable trade-off surfaces of any quasi-static output (Liu et al. 2017, Fig. 13).
// An axis is an operating variable (lever_angle_rad, motor_angle_rad, piston_travel_m,
// normal_force_N), any parameter by full name ("spring.preload"), or a lever ratio with
// l2 held fixed: "lever.l1_over_l2" (sets l1) or "lever.l0_over_l2" (sets l0).
// Computation only: no files here (studies/io/surface_output.hpp writes them).
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "analysis/written_name.hpp"
#include "model/actuator_params.hpp"

namespace clutchopt {

/// Grid values per axis and cells per surface (x points × y points) accepted: the work
/// (one quasi-static evaluation per cell) and the files stay bounded. Measured with the
/// test build: 1000 × 1000 cells wrote a 58 MB CSV and a 109 MB SVG in 45 s of CPU, so
/// the cap is 250 000 cells (about 15 MB and 27 MB); the shipped surfaces have 5151.
inline constexpr int kMinAxisPoints = 2;
inline constexpr int kMaxAxisPoints = 100000;
inline constexpr long long kMaxSurfaceCells = 250000;

struct SurfaceAxis {
  std::string variable;  ///< name as above
  double from = 0.0;     ///< first value [SI unit of the variable]
  double to = 1.0;       ///< last value [SI unit of the variable]
  int points = 41;       ///< number of grid values, ≥ 2
  bool log = false;      ///< logarithmic spacing (from, to > 0)
  std::vector<double> Values() const;
};

struct SurfaceSpec {
  std::string name;                            ///< folder name of the result
  std::string title;                           ///< plot title
  std::string output = "aiding_force_N";       ///< a QuasiStaticOutputNames() entry
  SurfaceAxis x;
  SurfaceAxis y;
  std::string at_variable = "motor_angle_rad"; ///< operating point when no axis is one
  double at_value = 36.0;                      ///< [SI unit of at_variable]
  WrittenName x_written, y_written, at_written;  ///< as the user wrote x, y and at_variable
  /// Colour-scale limits of the plot [unit of the output]; equal = automatic. Values
  /// outside are drawn in the end colours (the CSV keeps them all).
  double color_min = 0.0;
  double color_max = 0.0;
};

struct SurfaceResult {
  SurfaceSpec spec;
  std::vector<double> x;       ///< x grid
  std::vector<double> y;       ///< y grid
  std::vector<double> values;  ///< output at (x[i], y[j]) stored at i * y.size() + j
  double At(std::size_t i, std::size_t j) const { return values[i * y.size() + j]; }
};

/// CSV column name with unit for a surface variable ("spring.preload" → "spring.preload_N",
/// "lever.l1_over_l2" → "lever.l1_over_l2_1"); an operating variable carries its unit already.
std::string SurfaceColumnName(const std::string& variable);

/// True for names accepted as a surface axis.
bool IsSurfaceVariable(const std::string& name);

/// Checks names and ranges; throws std::invalid_argument with the offending field.
void CheckSurfaceSpec(const SurfaceSpec& spec);

/// An operating point of the grid that the design cannot reach (OperatingReachError: a
/// normal or piston force above what the diaphragm gives, or a lever angle, motor angle or
/// travel outside the lever's range, model/lever_range.hpp, for the parameters of that cell).
struct SurfaceReachProblem {
  std::string axis;     ///< "x", "y" (the axis that sweeps the force) or "at" (the fixed point)
  std::string message;  ///< "normal_force_N = V: ... allowed [0, MAX] N", with the cell when an axis sweeps a parameter
  std::string key = "to";  ///< the axis' key that holds the value: "from" or "to" (unused for "at")
};

/// Checks every cell's operating point before any is evaluated (cheap: no quasi-static
/// evaluation); nullopt when the design reaches them all. Assumes CheckSurfaceSpec passed.
std::optional<SurfaceReachProblem> FindUnreachableSurfacePoint(const ActuatorParams<double>& params, const SurfaceSpec& spec);

/// Everything about the grid that refuses it as input, before any cell is evaluated (the
/// lever's kinematics and the parameter checks, no quasi-static evaluation): an operating
/// point beyond reach (FindUnreachableSurfacePoint), a cell whose parameters are invalid
/// (Validate, e.g. l0 >= l2; `axis` names the parameter axis), and, for an output that needs
/// the diaphragm's laws (DependsOnDiaphragmLaws), a cell whose piston travel lies outside the
/// valid travel (`axis` names the operating axis, or "at"). Names and values as written
/// (WrittenName), with the allowed range. nullopt when every cell can be computed; only a
/// non-finite output is left to ComputeSurface. Assumes CheckSurfaceSpec passed.
std::optional<SurfaceReachProblem> FindSurfaceInputProblem(const ActuatorParams<double>& params, const SurfaceSpec& spec);

/// Evaluates the surface. Throws std::invalid_argument for what FindSurfaceInputProblem
/// finds (checked first, "x: ..." / "y: ..." / "at: ...") and for a cell whose output is not
/// finite, naming the axis values. `before_row`, when given, is called with the number of
/// rows done before each row of x (a stop check: it may throw).
SurfaceResult ComputeSurface(const ActuatorParams<double>& params, const SurfaceSpec& spec,
                             const std::function<void(std::size_t rows_done)>& before_row = {});

}  // namespace clutchopt
