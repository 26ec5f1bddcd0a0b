// `clutchopt run STUDY.toml`: runs every section of a study file into results/.
// Exit codes: 0 done; 2 bad input (nothing written); 3 finished, but some cases of a
// many-case section failed (recorded in cases.sqlite, counted in summary.json) or a section
// did not meet what it was asked for (listed in summary.json's requirements_not_met, e.g. a
// [[robust]] failure target), or a single-run section's result left the model's validity
// (InvalidResultError: a [[simulation]] trajectory past the diaphragm's valid travel;
// nothing written); 1 other errors.
// Under mpirun every rank runs this; rank 0 alone prints, writes and owns the case database.
#include <cstdio>
#include <cstdlib>
#include <optional>

#include "studies/cli/cli_options.hpp"
#include "studies/cli/commands.hpp"
#include "studies/engine/cluster.hpp"
#include "studies/io/input_error.hpp"
#include "studies/io/invalid_result_error.hpp"
#include "studies/io/stop_request.hpp"
#include "studies/study_runner.hpp"
#include "studies/io/text.hpp"

namespace clutchopt {

void RegisterRunCommand(CLI::App& app) {
  auto* command = app.add_subcommand("run", "run a study file (surfaces, designs of experiments, ...) into an output folder");
  auto options = std::make_shared<StudyOptions>();
  auto resume = std::make_shared<bool>(false);
  auto restart = std::make_shared<bool>(false);
  command->add_option("study", options->study_file, "study file (TOML), e.g. studies/fig13.toml")->required();
  command->add_option("--out", options->out, "output folder (default: results/<study name>)")->check(kNonEmptyPath);
  command->add_option("--set", options->assignments, "override a parameter after the study's own, name=value")->take_all();
  command->add_option("--jobs,-j", options->jobs,
                      "threads evaluating cases (default 0: all cores; 1 per rank under mpirun)");
  command->add_option("--max-work", options->max_work,
                      "the most estimated work one section, and the study in all, may ask for, in model evaluations (default 1e10, a few "
                      "hours of one thread; every section's estimate is printed before the first case; "
                      "docs/reliability.md#bounded-work)")
      ->default_str("1e10");  // also the example of its "not a decimal number" message
  auto* resume_flag = command->add_flag("--resume", *resume,
                                        "continue an interrupted run from its case database (results/.NAME.cases/)");
  command->add_flag("--restart", *restart, "discard the case database of an interrupted run and start afresh")
      ->excludes(resume_flag);
  command->add_flag("--no-progress", [options](std::int64_t) { options->progress = false; },
                    "no progress or status lines: stderr holds only warnings and errors");
  command->add_flag("--no-html", [options](std::int64_t) { options->html = false; },
                    "do not write the interactive report page index.html into the output folder");
  command->callback([options, resume, restart] {
    options->resume = *resume ? StudyResume::kResume : *restart ? StudyResume::kRestart : StudyResume::kFresh;
    // Joins the MPI job under mpirun; reset() stops the workers and finalises MPI.
    std::optional<engine::Cluster> cluster;
    cluster.emplace();
    options->cluster = &*cluster;
    if (cluster->rank() != 0) {
      // A worker rank: rank 0 reports every error; a worker leaves with the same exit code, silently.
      int exit_code = 0;
      try {
        RunStudyWithOutcome(*options);
      } catch (const InputError&) {
        exit_code = 2;
      } catch (const std::exception&) {
        exit_code = 1;
      }
      options->cluster = nullptr;
      cluster.reset();
      std::_Exit(exit_code);
    }
    StudyOutcome outcome;
    try {
      outcome = RunStudyWithOutcome(*options);
    } catch (const std::exception& error) {
      if (!cluster->distributed()) throw;
      // Under mpiexec, ending the job while worker ranks hold cases (a stop or an error during
      // a round) is MPI_Abort, in the cluster's destructor, before main() could say why: say it
      // here, once, and end the job with the exit code main() would give.
      const auto* stop = dynamic_cast<const StopRequested*>(&error);
      const int exit_code = stop                                              ? 128 + stop->signal()
                            : dynamic_cast<const InputError*>(&error)         ? 2
                            : dynamic_cast<const InvalidResultError*>(&error) ? 3
                                                                              : 1;
      std::fprintf(stderr, stop ? "clutchopt: %s\n" : "clutchopt: error: %s\n", MessageText(error.what()).c_str());
      std::fflush(stderr);
      options->cluster = nullptr;
      cluster->StopWorkers(exit_code);
      cluster.reset();
      std::exit(exit_code);
    }
    options->cluster = nullptr;
    cluster.reset();
    // --no-progress: only what went wrong (the lines below); a study that succeeds prints nothing.
    if (options->progress)
      std::fprintf(stderr, "clutchopt: wrote %s (summary.json and one folder per section)\n", MessageText(outcome.folder).c_str());
    for (const auto& why : outcome.requirements_not_met) std::fprintf(stderr, "clutchopt: not met: %s\n", MessageText(why).c_str());
    for (const auto& folder : outcome.plots_not_drawn)
      std::fprintf(stderr, "clutchopt: %s: no case is done, so no plot was drawn (a note %s/*.no-plot.txt for each)\n",
                   folder.c_str(), folder.c_str());
    if (outcome.failed_cases > 0)
      std::fprintf(stderr, "clutchopt: %lld of %lld cases failed (status 'failed' in cases.sqlite); exit code 3\n",
                   static_cast<long long>(outcome.failed_cases), static_cast<long long>(outcome.cases));
    if (!outcome.requirements_not_met.empty())
      std::fprintf(stderr, "clutchopt: %zu requirement(s) not met; exit code 3\n", outcome.requirements_not_met.size());
    if (outcome.failed_cases > 0 || !outcome.requirements_not_met.empty()) {
      std::fflush(stderr);
      std::exit(3);
    }
  });
}

}  // namespace clutchopt
