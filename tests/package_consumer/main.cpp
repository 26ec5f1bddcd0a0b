// Uses the installed model headers: prints Fseq at the paper's 3000 N design point.
#include <cstdio>

#include "model/quasi_static.hpp"

int main() {
  const clutchopt::ActuatorParams<double> params;
  const auto q = clutchopt::EvaluateQuasiStaticAt(params, clutchopt::OperatingVariable::motor_angle, 36.0);
  std::printf("aiding_force_N=%.3f\n", q.aiding_force);
  return q.aiding_force > 0.0 ? 0 : 1;
}
