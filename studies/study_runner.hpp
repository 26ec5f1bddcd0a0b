// Runs a study file: shared parameters, then each section ([[surface]], ...) in file order,
// each into its own sub-folder of one atomically committed output folder.
//   name = "fig13"                 # default output folder results/<name>
//   description = "..."
//   parameters_file = "x.toml"     # optional, relative to the study file
//   [parameters]                   # optional overrides, same keys as a parameter file
//   [[surface]] ...                # see surface_section.hpp
// A section kind is one entry of the table in study_runner.cpp: a check and a runner.
// Every section is checked (spec read and validated, referenced files readable) before
// the first one runs, so a bad section fails at once with its file:line: field message.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "studies/json.hpp"

#include "studies/output_directory.hpp"
#include "studies/parameter_file.hpp"
#include "studies/toml_fields.hpp"

namespace clutchopt {

/// Runs one section: reads `section`, computes, writes into out under `folder` + "/",
/// and returns its summary.
using StudySectionRunner = std::function<Json(const TomlContext& section, const ResolvedParameters& params,
                                                        const OutputDirectory& out, const std::string& folder)>;

/// Checks one section without computing or writing: reads and validates its spec and
/// whatever else is cheap that the runner would reject (e.g. a data file that cannot be
/// read). Throws InputError naming file, line and field.
using StudySectionCheck = std::function<void(const TomlContext& section, const ResolvedParameters& params)>;

/// One section kind of a study file.
struct StudySectionKind {
  StudySectionCheck check;
  StudySectionRunner run;
};

struct StudyOptions {
  std::string study_file;
  std::string out;                       ///< empty: results/<name>
  std::vector<std::string> assignments;  ///< --set, applied after the study's parameters
};

/// Reads the study and checks every section as RunStudy does first, without running or
/// writing anything; throws InputError for the first bad section.
void CheckStudy(const StudyOptions& options);

/// Checks every section, then runs them; returns the output folder written.
std::string RunStudy(const StudyOptions& options);

}  // namespace clutchopt
