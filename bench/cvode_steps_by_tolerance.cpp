// CVODE's step counts against the work estimate (simulate/work_estimate.hpp) over the
// tolerances a study may ask for (issue 25, item 4: a scenario at rtol 1e-14 ran past 120 s
// on an estimate of a fixed 5000 steps per simulated second). The scenario: the closed-loop
// [[doe]] section of the shipped studies/doe_sizing.toml (a 0 -> 3000 N step at 10 ms,
// samples every 1 ms), simulated as its cases simulate it (SimulateAdaptive,
// record_states = false), for every DESIGN_STRIDE-th of its 256 Latin-hypercube designs.
// Printed per tolerance pair: the largest and the median step count over those designs,
// CVODE's right-hand sides, the wall time of one simulation, and SimulationSteps' estimate
// with the ratio estimate / largest count (>= 1: the estimate is above every count).
// A plain program (a table of counts, not a timing benchmark); not run by ctest.
// Run: ./build/bench/cvode_steps_by_tolerance [DESIGN_STRIDE (default 32)] [DURATION_S (default 0.8)]
//        [RTOL:ATOL,RTOL:ATOL,... (default: the table in docs/reliability.md#bounded-work)]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "analysis/case_outputs.hpp"
#include "optimize/pid_tuning.hpp"
#include "simulate/adaptive.hpp"
#include "simulate/closed_loop.hpp"
#include "simulate/work_estimate.hpp"
#include "studies/kinds/doe_section.hpp"
#include "studies/io/toml_fields.hpp"
#include "studies/io/toml_file.hpp"

using namespace clutchopt;

namespace {

// The designs of the closed-loop [[doe]] section of studies/doe_sizing.toml.
std::vector<ActuatorParams<double>> DoeSizingDesigns(StepScenario& scenario) {
  toml::table root = ParseTomlFile(CLUTCHOPT_SOURCE_DIR "/studies/doe_sizing.toml");
  const ResolvedParameters params = ParameterBuilder().Resolve();
  const toml::array* sections = root["doe"].as_array();
  if (!sections || sections->size() < 2) throw std::runtime_error("doe_sizing.toml: no second [[doe]] section");
  const TomlContext context{*(*sections)[1].as_table(), "doe_sizing.toml", "doe[2]"};
  const DoeSpec spec = ReadDoeSpec(context, params);
  if (spec.name != "closed_loop" || spec.scenarios.size() != 1) throw std::runtime_error("doe_sizing.toml: doe[2] is not closed_loop");
  scenario = spec.scenarios[0];
  const auto cases = MakeDoeCases(spec, params);
  std::vector<ActuatorParams<double>> designs;
  for (std::int64_t id = 0; id < cases->CaseCount(); ++id) {
    const std::vector<double> inputs = cases->CaseInputs(id);
    ActuatorParams<double> p = params.params;
    VisitFields(p, [&](const char* group, double& x, const FieldInfo& info) {
      for (std::size_t f = 0; f < spec.factors.size(); ++f)
        if (spec.factors[f].parameter == std::string(group) + "." + info.name) x = inputs[f];
    });
    designs.push_back(p);
  }
  return designs;
}

}  // namespace

int main(int argc, char** argv) {
  const int stride = argc > 1 ? std::atoi(argv[1]) : 32;
  const double duration_s = argc > 2 ? std::atof(argv[2]) : 0.8;
  StepScenario s;
  const std::vector<ActuatorParams<double>> all = DoeSizingDesigns(s);
  std::vector<ActuatorParams<double>> designs;
  for (std::size_t k = 0; k < all.size(); k += static_cast<std::size_t>(std::max(stride, 1))) designs.push_back(all[k]);
  const Scenario run = optimize::NormalForceStepScenario(s.step_time_s, duration_s, s.sample_interval_s, s.target_normal_force_N);
  // rtol with atol = rtol / 100 (the scenarios' default ratio, 1e-6 / 1e-8); then atol alone
  // at the default rtol 1e-6, and rtol alone at the default atol 1e-8.
  std::vector<std::pair<double, double>> tolerances;
  for (int e = 2; e <= 14; ++e) tolerances.push_back({std::pow(10.0, -e), std::pow(10.0, -e - 2)});
  for (const double atol : {1e-2, 1e-4, 1e-10, 1e-12, 1e-14, 1e-16}) tolerances.push_back({1e-6, atol});
  for (const double rtol : {1e-2, 1e-10, 1e-14}) tolerances.push_back({rtol, 1e-8});
  // Or the pairs given as RTOL:ATOL,RTOL:ATOL,...
  if (argc > 3) {
    tolerances.clear();
    for (const char* p = argv[3]; *p;) {
      char* end = nullptr;
      const double rtol = std::strtod(p, &end);
      const double atol = std::strtod(end + 1, &end);
      tolerances.push_back({rtol, atol});
      p = *end ? end + 1 : end;
    }
  }
  std::printf("%zu designs (every %d-th of %zu), %.3g s, samples every %.3g s\n", designs.size(), stride, all.size(), duration_s,
              s.sample_interval_s);
  std::printf("| rtol | atol | steps, largest | steps, median | right-hand sides, largest | one simulation [ms], largest | "
              "estimate | estimate / largest |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (const auto& [rtol, atol] : tolerances) {
    std::vector<long> steps;
    long rhs = 0;
    double slowest_ms = 0.0;
    std::string failure;
    for (const auto& design : designs) {
      ForceAidedSystem<double> system;
      system.actuator = design;
      AdaptiveOptions options;
      options.relative_tolerance = rtol;
      options.absolute_tolerance = atol;
      options.record_states = false;
      const auto start = std::chrono::steady_clock::now();
      try {
        const Trajectory<double> t = SimulateAdaptive(system, run, options);
        steps.push_back(t.steps);
        rhs = std::max(rhs, t.rhs_evaluations);
      } catch (const std::exception& error) {
        failure = error.what();
      }
      slowest_ms = std::max(slowest_ms, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    }
    std::sort(steps.begin(), steps.end());
    const double estimate = SimulationSteps(duration_s, s.sample_interval_s, false, 0.0, rtol, atol);
    if (steps.empty()) {
      std::printf("| %.0e | %.0e | failed: %s | | | %.1f | %.3g | |\n", rtol, atol, failure.substr(0, 80).c_str(), slowest_ms, estimate);
      continue;
    }
    std::printf("| %.0e | %.0e | %ld | %ld | %ld | %.1f | %.3g | %.2f |%s\n", rtol, atol, steps.back(), steps[steps.size() / 2], rhs,
                slowest_ms, estimate, estimate / static_cast<double>(steps.back()),
                failure.empty() ? "" : (" (" + std::to_string(designs.size() - steps.size()) + " failed)").c_str());
    std::fflush(stdout);
  }
  return 0;
}
