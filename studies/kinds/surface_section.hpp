// The [[surface]] section of a study file and the --x/--y axis syntax of the CLI.
//   [[surface]]
//   name = "fig13a"                     # output sub-folder
//   title = "Fseq over lever angle and preload"
//   output = "aiding_force_N"           # any quasi-static output (clutchopt quasi-static)
//   x = { variable = "lever_angle_rad", from = 0.0, to = 0.5, points = 51 }
//   y = { variable = "spring.preload", from = 0.0, to = 5000.0, points = 41, log = false }
//                                       # points: [2, 100000], default 41 (also --x/--y's POINTS)
//   at = { motor_angle_rad = 36.0 }     # operating point when no axis is one
// An axis or `at` takes every name --set and `at` take, computed in SI: the operating keys of
// kOperatingKeys (model/quasi_static.hpp, piston_travel_mm in mm), a parameter by full name
// and a length's NAME_mm in mm (lever.slider_arm_mm), its from/to checked in mm; a
// parameter's column is in SI (lever.slider_arm_m), an operating key's as written
// (piston_travel_mm, in mm: studies/io/surface_output.cpp).
//   color_range = [-1000.0, 1000.0]      # optional colour-scale limits of the plot
#pragma once

#include "studies/kinds/section_kind.hpp"

#include <string>

#include "analysis/surface.hpp"

namespace clutchopt {

struct TomlContext;  // studies/io/toml_fields.hpp

/// Reads one [[surface]] table; throws InputError with file, line and field.
SurfaceSpec ReadSurfaceSpec(const TomlContext& context);

/// Parses "NAME=FROM:TO:POINTS[:log]" from the command line. POINTS is a whole number in
/// decimal digits ("3.0" and "3e0" are refused). NAME and the ends as a [[surface]] axis
/// takes them (below).
/// `written` (when given) receives NAME as written when it is not the axis' SI name.
SurfaceAxis ParseAxisArgument(const std::string& option, const std::string& text, WrittenName* written = nullptr);

/// Sets the surface's operating point `variable` = `value` as written: a key of
/// kOperatingKeys (model/quasi_static.hpp), kept in SI (piston_travel_mm = 5 as
/// piston_travel_m = 0.005); an unknown name is left for CheckSurfaceSpec to name.
void SetSurfaceAt(SurfaceSpec& spec, const std::string& variable, double value);

/// The [[surface]] kind for the study runner's table.
/// The estimated work (section_work.hpp): x.points x y.points quasi-static points.
SectionWork EstimateSurfaceWork(const SurfaceSpec& spec);

StudySectionKind SurfaceSectionKind();

}  // namespace clutchopt
