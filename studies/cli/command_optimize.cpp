// `clutchopt optimize STUDY.toml`: runs a study whose sections are [[optimize]] problems
// (optionally with other sections), with solver/start/seed overrides. Exit code 3 when a
// section ends infeasible: an infeasible design is never reported as a success.
#include <cstdio>
#include <fstream>
#include <sstream>

#include <toml++/toml.h>

#include "studies/cli/cli_options.hpp"
#include "studies/cli/commands.hpp"
#include "studies/cli/decimal_options.hpp"
#include "studies/kinds/optimize_fields.hpp"
#include "studies/io/json.hpp"
#include "studies/kinds/optimize_section.hpp"
#include "studies/study_runner.hpp"
#include "studies/io/text.hpp"

namespace clutchopt {

void RegisterOptimizeCommand(CLI::App& app) {
  auto* command = app.add_subcommand("optimize", "solve the [[optimize]] design problems of a study file "
                                                 "(Ipopt and NLopt, exact Jet gradients)");
  struct Options {
    StudyOptions study;
    std::vector<std::string> solvers;
    int starts = 0;        ///< set when --starts is given
    long long seed = 0;    ///< set when --seed is given
  };
  auto o = std::make_shared<Options>();
  command->add_option("study", o->study.study_file, "study file (TOML), e.g. studies/optimize_sizing.toml")->required();
  command->add_option("--out", o->study.out, "output folder (default: results/<study name>)")->check(kNonEmptyPath);
  command->add_option("--set", o->study.assignments, "override a parameter after the study's own, name=value")->take_all();
  // These set the [[optimize]] keys of the same names in every section; the study reader
  // checks them like the file's own values (one check, one message).
  command->add_option("--solver", o->solvers, "solver(s) instead of each section's `solvers` (ipopt, slsqp, mma, lbfgs, "
                      "cobyla, bobyqa, neldermead, direct, crs2, isres, mlsl)")->take_all();
  // Integers through the one decimal check (studies/cli/decimal_options.hpp) with the
  // [[optimize]] keys' ranges: as text, "010" and a 20-digit number gave toml++'s parse text
  // and an empty value was ignored.
  const auto range = [](const char* key) {
    return SettingRange(FindSetting<OptimizeSectionSpec>(kSolverFields, key), std::string("--") + key);
  };
  CLI::Option* starts = command->add_option("--starts", o->starts, "number of starts instead of each section's `starts` "
                                            "(1 = the given start only)")->check(range("starts"));
  command->add_option("--max-work", o->study.max_work,
                      "the most estimated work one section, and the study in all, may ask for, in model evaluations "
                      "(default 1e10; docs/reliability.md#bounded-work)")
      ->default_str("1e10");  // also the example of its "not a decimal number" message
  CLI::Option* seed = command->add_option("--seed", o->seed, "random seed for extra starts and stochastic solvers, instead "
                                          "of each section's `seed`")->check(range("seed"));
  command->callback([o, starts, seed] {
    if (!o->solvers.empty()) {
      toml::array names;
      for (const auto& name : o->solvers) names.push_back(name);
      std::ostringstream text;
      text << names;
      o->study.section_settings.push_back({"optimize", "solvers", text.str()});
    }
    if (starts->count() > 0) o->study.section_settings.push_back({"optimize", "starts", std::to_string(o->starts)});
    if (seed->count() > 0) o->study.section_settings.push_back({"optimize", "seed", std::to_string(o->seed)});
    const StudyOutcome outcome = RunStudyWithOutcome(o->study);
    const std::string& folder = outcome.folder;
    std::ifstream file(folder + "/summary.json");
    const Json summary = Json::parse(file);
    int infeasible = 0;
    for (const auto& section : summary["sections"]) {
      if (section.value("kind", "") != "optimize") continue;
      const bool feasible = section.value("feasible", false);
      std::fprintf(stderr, "clutchopt: %s: %s; objective %.6g %s (start %.6g)%s\n", MessageText(section["name"].get<std::string>()).c_str(),
                   section["status"].get<std::string>().c_str(), section["objective"].get<double>(),
                   section["results"][0]["objective_unit"].get<std::string>().c_str(),
                   section["objective_at_start"].get<double>(),
                   section.value("solvers_agree", true) ? "" : "; WARNING: the solvers disagree");
      if (!feasible) ++infeasible;
    }
    std::fprintf(stderr, "clutchopt: wrote %s (summary.json and one folder per section)\n", MessageText(folder).c_str());
    if (infeasible > 0)
      std::fprintf(stderr, "clutchopt: %d section(s) INFEASIBLE: see most_violated in summary.json\n", infeasible);
    for (const std::string& section : outcome.requirements_not_met)
      if (section.find("INFEASIBLE") == std::string::npos) std::fprintf(stderr, "clutchopt: %s\n", MessageText(section).c_str());
    if (infeasible > 0 || !outcome.requirements_not_met.empty() || outcome.failed_cases > 0) throw CLI::RuntimeError(3);
  });
}

}  // namespace clutchopt
