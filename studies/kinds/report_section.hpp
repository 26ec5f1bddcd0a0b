// The [[report]] section: a reproduction report written from the study's own results.
//
// Every claim of a paper is one [[report.claim]]: the paper's number and what the model
// gives, read from the summary.json of a section that ran earlier in the same study, so no
// number of the report is typed by hand and a rerun that changes a result changes the report.
//
//   [[report]]
//   name = "report"                       # the section's folder (claims.csv, summary.json)
//   title = "Liu et al. 2017 reproduced"
//   introduction = "..."                  # optional Markdown paragraph under the title
//   [[report.claim]]
//   group = "Figs. 14-16: step responses" # claims of one group share a table and its images
//   claim = "the spring shortens t90 of the 36 rad step"
//   paper = -0.19                         # the paper's number, in `unit`
//   paper_text = "19-24 % faster"         # optional: the paper's words, shown beside the number
//   unit = "1"
//   model = "fig14_step_upward#/variants/0/manoeuvres/0/t90_s"   # FOLDER#JSON-POINTER
//   versus = "fig14_step_upward#/variants/1/manoeuvres/0/t90_s"  # optional
//   as = "change"                         # "value" (default), "ratio" = model / versus,
//                                         # "change" = model / versus - 1
//   scale = 1.0                           # optional factor: the model's SI value * scale is in `unit`
//   agree_within = 0.05                   # |model - paper| allowed, in `unit`, or
//   agree_within_percent = 10             # |model - paper| <= 10 % of |paper|
//   why = "..."                           # the reason where they differ (shown when they do)
//   images = ["fig14_step_upward/response.png"]   # optional, inside this study's output
//
// Optionally a second model column, the same claims with other parameters:
//   calibrated = { label = "calibrated motor",
//                  design_from = { summary = "../results/optimize_calibration/summary.json",
//                                  section = "response_times" } }
// design_from is read as a robust or sensitivity section's (studies/io/design_point.hpp; the
// path relative to the study file): the variables of that optimisation's optimum replace the
// study's values. Every section the claims read (model, versus) runs a second time with them,
// into REPORT_FOLDER/calibrated/FOLDER/, and the report shows the calibrated value and its
// verdict beside the first column, which stays as it was. Only single-run sections can run
// again (a many-case section is refused). A missing, unreadable or infeasible summary is
// refused with exit 2 before anything runs.
//
// FOLDER is the name of a section listed before the report in the same study file; the
// pointer (RFC 6901) addresses a number in that section's summary.json. The report writes
// REPORT.md at the root of the study's output folder (so a study has at most one [[report]]),
// with relative links to the images; every image must exist, and every pointer must name a
// finite number, or the study fails before anything is committed.
#pragma once

#include "studies/kinds/section_kind.hpp"

#include <optional>
#include <string>
#include <vector>

#include "studies/io/design_point.hpp"
#include "studies/io/json_fwd.hpp"
#include "studies/io/output_directory.hpp"
#include "studies/io/parameter_file.hpp"

namespace clutchopt {

struct TomlContext;  // studies/io/toml_fields.hpp

enum class ClaimComparison { value, ratio, change };

struct ReportClaim {
  std::string group;
  std::string claim;
  double paper = 0.0;        ///< [unit]
  std::string paper_text;    ///< the paper's own words; may be empty
  std::string unit;          ///< unit of paper, model and agree_within
  std::string model;         ///< "FOLDER#/json/pointer"
  std::string versus;        ///< the same, or empty
  ClaimComparison comparison = ClaimComparison::value;
  double scale = 1.0;        ///< model value [SI] * scale = value [unit]
  double agree_within = 0.0; ///< absolute tolerance [unit] (when agree_within_percent is not set)
  std::optional<double> agree_within_percent;  ///< relative tolerance, % of |paper|
  std::string why;
  std::vector<std::string> images;  ///< relative to the study's output folder
  std::string where;                ///< "file:line: report[1].claim[3]" for messages
};

/// The second model column: the parameters it is computed with.
struct ReportCalibrated {
  std::string label;   ///< the column's heading, e.g. "calibrated motor"
  DesignPoint design;  ///< the values set (full SI names) and where they come from
  std::string where;   ///< "file:line: report[1].calibrated" for messages
};

struct ReportSpec {
  std::string name;
  std::string title;
  std::string introduction;
  std::vector<ReportClaim> claims;
  std::optional<ReportCalibrated> calibrated;
};

/// Sub-folder of the report's folder the sections run again into for the calibrated column:
/// REPORT_FOLDER/calibrated/FOLDER/summary.json.
inline constexpr const char* kCalibratedSubfolder = "calibrated";

/// One claim with the model's value, as the report shows it.
struct ClaimOutcome {
  double model = 0.0;      ///< [unit]
  double tolerance = 0.0;  ///< [unit]
  bool agree = false;
};

/// Reads and checks one [[report]] table; every claim's FOLDER must be a section listed
/// before the report in the study file (context.file). `calibrated`, when given, is read
/// with the study's parameters `params` (its summary must exist and hold a feasible
/// optimum). Throws InputError (file:line:field).
ReportSpec ReadReportSpec(const TomlContext& context, const ResolvedParameters& params);

/// The folders the claims read (model and versus), each once, in the order of first use.
std::vector<std::string> ReportSourceFolders(const ReportSpec& spec);

/// `params` with the calibrated column's values set (origin: the summary they come from);
/// `spec.calibrated` must be set.
ResolvedParameters CalibratedParameters(const ReportSpec& spec, const ResolvedParameters& params);

/// The model's value of `claim` from the summaries (folder -> summary.json) and whether it
/// agrees with the paper. Throws InputError naming the claim when a pointer names no finite number.
ClaimOutcome EvaluateClaim(const ReportClaim& claim, const Json& summaries_by_folder);

/// The Markdown of REPORT.md; `outcomes` parallel to spec.claims, and so is `calibrated`
/// (the second column's outcomes) when spec.calibrated is set (else empty).
std::string ReportMarkdown(const ReportSpec& spec, const std::vector<ClaimOutcome>& outcomes,
                           const std::vector<ClaimOutcome>& calibrated = {});

/// Reads the earlier sections' summaries from the staging folder (and, with `calibrated`,
/// their second runs from folder/calibrated/, which the study runner writes before this),
/// evaluates every claim, checks the images, writes REPORT.md (root), claims.csv and
/// summary.json (folder).
Json RunReportSection(const TomlContext& context, const ResolvedParameters& params, const OutputDirectory& out,
                      const std::string& folder);

/// The [[report]] kind for the study runner's table.
/// The estimated work of the report itself (section_work.hpp): none, it reads the other
/// sections' summaries. The runner adds the sections that a calibrated column runs again.
SectionWork EstimateReportWork();

StudySectionKind ReportSectionKind();

}  // namespace clutchopt
