#include "studies/section_kinds.hpp"

#include "studies/kinds/doe_section.hpp"
#include "studies/kinds/fit_section.hpp"
#include "studies/kinds/montecarlo_section.hpp"
#include "studies/kinds/optimize_section.hpp"
#include "studies/kinds/optimum_surface_output.hpp"
#include "studies/kinds/pareto_section.hpp"
#include "studies/kinds/quasi_static_section.hpp"
#include "studies/kinds/report_section.hpp"
#include "studies/kinds/robust_section.hpp"
#include "studies/kinds/sensitivity_section.hpp"
#include "studies/kinds/simulation_section.hpp"
#include "studies/kinds/surface_section.hpp"
#include "studies/kinds/upshift_section.hpp"

namespace clutchopt {

std::map<std::string, StudySectionKind> BuiltInSectionKinds() {
  return {
      {"surface", SurfaceSectionKind()},
      {"upshift", UpshiftSectionKind()},
      {"simulation", SimulationSectionKind()},
      {"optimize", OptimizeSectionKind()},
      {"fit", FitSectionKind()},
      {"doe", DoeSectionKind()},
      {"report", ReportSectionKind()},
      {"quasi_static", QuasiStaticSectionKind()},
      {"optimum_surface", OptimumSurfaceSectionKind()},
      {"pareto", ParetoSectionKind()},
      {"montecarlo", MonteCarloSectionKind()},
      {"sensitivity", SensitivitySectionKind()},
      {"robust", RobustSectionKind()},
  };
}

}  // namespace clutchopt
