// Runs a study file: shared parameters, then each section ([[surface]], ...) in file order,
// each into its own sub-folder of one atomically committed output folder.
//   name = "fig13"                 # default output folder results/<name>
//   description = "..."
//   parameters_file = "x.toml"     # optional, relative to the study file
//   [parameters]                   # optional overrides, same keys as a parameter file
//   [[surface]] ...                # see surface_section.hpp
// A section kind is one line of the table in studies/section_kinds.cpp: a check and a run
// (single-run kinds: surface, simulation, optimize, fit, upshift, ...) or, for kinds with many
// cases (doe, montecarlo, ...), a reader of its spec, a maker of its engine::CaseSection and a
// writer of its products from the records (studies/kinds/section_kind.hpp). Many-case
// sections run on the study engine (studies/engine/): threads, MPI ranks, the case database
// cases.sqlite, --resume. Every section is checked (spec read and validated, referenced files
// readable) before the first one runs, so a bad section fails at once with its file:line:
// field message. Then every section's work is estimated (its kind's estimate,
// studies/kinds/section_work.hpp): a section above StudyOptions::max_work, or a study whose
// sections sum to more, is refused before
// anything runs or is written (docs/reliability.md#bounded-work).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "studies/io/json_fwd.hpp"
#include "studies/kinds/section_kind.hpp"

namespace clutchopt {

/// Adds a section kind under its study-file key (e.g. a kind defined outside this library,
/// such as the tests' engine kind). Call before running a study; replaces an existing key.
void RegisterStudySectionKind(const std::string& key, StudySectionKind kind);

namespace engine {
class Cluster;
}

/// --resume / --restart of a study with many-case sections (see engine/study_database.hpp).
enum class StudyResume { kFresh, kResume, kRestart };

/// A key set in every section of one kind as if the study file said it, e.g. `clutchopt
/// optimize --starts 4` is {"optimize", "starts", "4"}: the value is TOML text, read and
/// checked by the kind exactly like the file's own (one check for the file and the command
/// line; a bad value is reported at "command line: optimize[1].starts: ...").
struct SectionSetting {
  std::string kind;        ///< array-of-tables key, e.g. "optimize"
  std::string key;         ///< e.g. "solvers"
  std::string toml_value;  ///< e.g. "4" or "[\"ipopt\"]"
};

/// The most evaluation threads `--jobs` may ask for (`--jobs 100000` on 60 000 cases aborted
/// after two minutes and 2.3 GB, a thread failing to start).
inline constexpr int kMaxJobs = 1024;

struct StudyOptions {
  std::string study_file;
  std::string out;                       ///< empty: results/<name>
  std::vector<std::string> assignments;  ///< --set, applied after the study's parameters
  std::vector<SectionSetting> section_settings;  ///< applied to the study file's sections before checking
  StudyResume resume = StudyResume::kFresh;
  int jobs = 0;                      ///< evaluation threads; 0: all cores (1 per rank under MPI)
  engine::Cluster* cluster = nullptr;  ///< the MPI ranks; null: this process alone
  bool progress = true;              ///< progress lines on stderr
  bool html = true;                  ///< also write the report page index.html (studies/io/report_page.hpp)
  /// The most estimated work one section, and the sum over the study's sections, may ask for
  /// [model evaluations], >= 1
  /// (studies/kinds/section_work.hpp; `--max-work`).
  double max_work = kDefaultMaxWork;
};

/// What a run did.
struct StudyOutcome {
  std::string folder;             ///< output folder written; empty on an MPI worker rank
  std::int64_t cases = 0;         ///< cases of the many-case sections
  std::int64_t failed_cases = 0;  ///< of which failed
  std::int64_t evaluated_cases = 0;  ///< evaluated by this run (the rest were recorded before)
  /// Many-case sections none of whose cases is done: their tables are written, each plot is
  /// a note SCRIPT.no-plot.txt (summary: plots_not_drawn); the run has failed cases (exit 3).
  std::vector<std::string> plots_not_drawn;
  /// What a section promised and did not deliver ("folder: why"): its summary's
  /// `requirements_not_met` (a [[robust]] failure target not certified) and
  /// UnsuccessfulSectionReason (an infeasible optimum, a fit that did not converge). The
  /// CLI exits 3 when any is listed; the study's summary.json lists them too.
  std::vector<std::string> requirements_not_met;
};

/// Why a section's summary is not a full success ("" when it is): "feasible": false (an
/// optimum that violates a constraint) or a fit whose "status" is not "converged".
std::string UnsuccessfulSectionReason(const Json& section_summary);

/// Reads the study and checks every section as RunStudy does first, without running or
/// writing anything; throws InputError for the first bad section (or one whose estimated
/// work is above options.max_work, or a study whose sections sum to more).
void CheckStudy(const StudyOptions& options);

/// One section's estimated work, as the runner counts it (a [[report]] with a calibrated
/// column adds the sections it runs again).
struct StudySectionWork {
  std::string kind;    ///< "doe"
  std::string folder;  ///< the section's name
  SectionWork work;
};

/// Reads and checks the study as CheckStudy does and returns every section's estimated work,
/// in file order, without refusing any (options.max_work is not applied).
std::vector<StudySectionWork> EstimateStudyWork(const StudyOptions& options);

/// Checks every section, then runs them; returns the output folder written.
std::string RunStudy(const StudyOptions& options);

/// As RunStudy, with the case counts. On an MPI worker rank: evaluates what rank 0 sends.
StudyOutcome RunStudyWithOutcome(const StudyOptions& options);

}  // namespace clutchopt
