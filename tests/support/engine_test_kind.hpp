// A small many-case section kind for the engine's tests, `[[engine_test]]` (not part of
// clutchopt itself): case k has inputs x_m = 0.001 k, angle_rad = 0.1 k and outputs
//   force_N  = scale * 1000 * x_m + sin(angle_rad)
//   energy_J = scale * x_m * cos(angle_rad)
// Keys: name, cases (>= 1), scale, fail_ids (cases that throw "case K: deliberately failed"),
// nan_ids (cases whose energy_J is NaN), sleep_s (wall time per case; it changes no result, so
// it is not part of the signature: a resumed run may use another). Products: cases.csv, from
// the records streamed back from cases.sqlite (write_streamed_products).
#pragma once

namespace clutchopt::testing {

/// Registers [[engine_test]] with the study runner.
void RegisterEngineTestKind();

}  // namespace clutchopt::testing
