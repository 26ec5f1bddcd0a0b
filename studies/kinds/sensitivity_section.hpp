// The [[sensitivity]] section of a study file: local, Sobol or Morris sensitivities of case
// outputs (analysis/case_outputs.hpp) to model parameters at a design, evaluated case by case
// on the study engine.
//   [[sensitivity]]
//   name = "sobol_quasi_static"
//   title = "..."
//   method = "sobol"                 # local | sobol | morris
//   design_from = { summary = "../results/optimize_sizing_fitted/summary.json" }   # and/or design = {...}
//   factors = [ { parameter = "spring.preload", plus_minus_percent = 5.0 },    # range around the design value
//               { parameter = "lever.piston_arm_mm", from = 29.0, to = 31.0 },  # or from/to (mm for _mm)
//               { parameter = "lever.slider_arm_mm", plus_minus = 1.0 },        # or ± around the design
//               { parameter = "diaphragm.piston_force_scale", from = 0.95, to = 1.05 } ]
//   samples = 1024                   # sobol: N rows of Saltelli's scheme, N (d + 2) cases
//   trajectories = 40                # morris: r, r (d + 1) cases
//   levels = 4                       # morris: p, even
//   bootstrap = 500                  # sobol: resamples of the confidence intervals
//   confidence = 0.95
//   seed = 1
//   outputs = [...]; at = {...}; target_normal_force_N = ...; scenarios = [...]
// Local: one case per factor (no range: the derivative at the design; analysis/local_sensitivity.hpp).
// Sobol and Morris: the factors uniform over their ranges (uq/sobol_indices.hpp).
// Products: cases.csv, summary.json and, per method, sensitivities.csv + tornado.gp/.png/.svg
// (local), indices.csv + indices.gp/.png/.svg (sobol), morris.csv + morris.gp/.png/.svg (morris).
// docs/sensitivity.md documents every key.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "studies/io/case_outputs_reader.hpp"
#include "studies/io/design_point.hpp"
#include "studies/engine/case_section.hpp"
#include "studies/io/json_fwd.hpp"
#include "studies/io/output_directory.hpp"
#include "studies/io/parameter_file.hpp"
#include "uq/parameter_target.hpp"
#include "studies/kinds/section_kind.hpp"

namespace clutchopt {

struct TomlContext;  // studies/io/toml_fields.hpp

enum class SensitivityMethod { local, sobol, morris };

/// "local", "sobol", "morris".
const char* SensitivityMethodName(SensitivityMethod method);

/// Most cases of one [[sensitivity]] section.
inline constexpr std::int64_t kMaxSensitivityCases = 2000000;

struct SensitivityFactor {
  ParameterTarget target;
  double from = 0.0, to = 0.0;  ///< sobol, morris: the uniform range [SI]
};

struct SensitivitySpec : CaseOutputSpec {
  std::string name;
  std::string title;
  std::string where;
  SensitivityMethod method = SensitivityMethod::sobol;
  DesignPoint design;
  std::vector<SensitivityFactor> factors;
  std::int64_t samples = 0;       ///< sobol: N
  std::int64_t trajectories = 0;  ///< morris: r
  int levels = 4;                 ///< morris: p
  int bootstrap = 500;            ///< sobol
  double confidence = 0.95;
  std::uint64_t seed = 1;

  std::int64_t CaseCount() const;
};

/// Reads and checks one [[sensitivity]] table; InputError "FILE:LINE: FIELD: ..." for a bad key.
SensitivitySpec ReadSensitivitySpec(const TomlContext& section, const ResolvedParameters& params);

std::unique_ptr<engine::CaseSection> MakeSensitivityCases(const SensitivitySpec& spec);

/// Writes the products under `folder` + "/" and returns the summary.
Json WriteSensitivityProducts(const SensitivitySpec& spec, const std::vector<engine::CaseRecord>& records_by_id,
                              const OutputDirectory& out, const std::string& folder);

/// The [[sensitivity]] entry of the study runner's section table.
/// The estimated work (section_work.hpp): CaseCount() x CaseOutputWork.
SectionWork EstimateSensitivityWork(const SensitivitySpec& spec);

StudySectionKind SensitivitySectionKind();

}  // namespace clutchopt
