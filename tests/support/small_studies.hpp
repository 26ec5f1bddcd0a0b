// Small study files for the tests that run the `clutchopt` executable: written once here so
// that every test means the same study by the same name.
#pragma once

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

}  // namespace clutchopt::testing
