// A name as the user wrote it when it is not the SI one clutchopt computes with
// ("piston_travel_mm" for piston_travel_m, "lever.slider_arm_mm" for lever.slider_arm): a value
// written for it × to_si = the SI value. Messages name such a key and its values as written,
// and the products record an operating key so (a [[surface]] axis or `at`, a case section's
// `at`: studies/io/surface_output.cpp, studies/io/case_outputs_reader.cpp).
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

namespace clutchopt {

struct WrittenName {
  std::string name;  ///< "" = the SI name itself
  double to_si = 1.0;

  /// The name to show for the SI name `si_name`: as written, or `si_name` when written so.
  std::string Shown(const std::string& si_name) const { return name.empty() ? si_name : name; }

  /// A value [SI] in the written unit, to 15 digits, so that 0.015 m shows as 15 mm, not
  /// 14.999999999999998; the value itself when written in SI.
  double Shown(double value_si) const {
    if (to_si == 1.0) return value_si;
    char digits[40];
    std::snprintf(digits, sizeof digits, "%.15g", value_si / to_si);
    return std::strtod(digits, nullptr);
  }
};

}  // namespace clutchopt
