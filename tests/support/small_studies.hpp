// Small study files for the tests that run the `clutchopt` executable: written once here so
// that every test means the same study by the same name.
#pragma once

#include <string>

namespace clutchopt::testing {

/// 16 quasi-static cases of the doe_sizing kind (a Sobol design over two spring
/// parameters): about a second on the test build, with progress lines and a case database.
inline constexpr const char* kSixteenCaseDoeStudy =
    "name = \"sizing\"\n"
    "[[doe]]\n"
    "name = \"quasi_static\"\n"
    "method = \"sobol\"\n"
    "samples = 16\n"
    "seed = 1\n"
    "factors = [ { parameter = \"spring.preload\", from = 2000.0, to = 5000.0 },\n"
    "            { parameter = \"spring.stiffness\", from = 2.0e4, to = 1.5e5 } ]\n"
    "target_normal_force_N = 3000.0\n"
    "at = { normal_force_N = 3000.0 }\n"
    "outputs = [\"min_fail_safe_margin_N\", \"peak_motor_current_engaging_A\"]\n"
    "main_effect_bins = 4\n";

/// kSixteenCaseDoeStudy with its second factor (spring.stiffness) replaced by `factor`, an
/// inline table such as { parameter = "lever.spring_attachment_arm_mm", from = 95.0, to = 99.0 }.
inline std::string SixteenCaseDoeStudyWithFactor(const std::string& factor) {
  const std::string stiffness = "{ parameter = \"spring.stiffness\", from = 2.0e4, to = 1.5e5 }";
  std::string text = kSixteenCaseDoeStudy;
  return text.replace(text.find(stiffness), stiffness.size(), factor);
}

}  // namespace clutchopt::testing
