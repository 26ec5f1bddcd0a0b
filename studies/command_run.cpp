// `clutchopt run STUDY.toml`: runs every section of a study file into results/.
#include <cstdio>

#include "studies/commands.hpp"
#include "studies/study_runner.hpp"

namespace clutchopt {

void RegisterRunCommand(CLI::App& app) {
  auto* command = app.add_subcommand("run", "run a study file (surfaces, ...) into an output folder");
  auto options = std::make_shared<StudyOptions>();
  command->add_option("study", options->study_file, "study file (TOML), e.g. studies/fig13.toml")->required();
  command->add_option("--out", options->out, "output folder (default: results/<study name>)");
  command->add_option("--set", options->assignments, "override a parameter after the study's own, name=value")->take_all();
  command->callback([options] {
    const std::string folder = RunStudy(*options);
    std::fprintf(stderr, "clutchopt: wrote %s (summary.json and one folder per section)\n", folder.c_str());
  });
}

}  // namespace clutchopt
