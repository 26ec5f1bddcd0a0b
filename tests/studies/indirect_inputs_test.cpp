// Issue 25, data loss 1, through the `clutchopt` executable: no command replaces an output
// folder that holds a file it reads, whether the command line names the file or another
// input does (`diaphragm_fit` in a parameter file, a study's [parameters] or a
// [[montecarlo]]/[[robust]] section, `design_from` in [[montecarlo]]/[[sensitivity]], a
// study's `parameters_file`, a [[fit]] section's `data`). Each refusal is checked for exit
// code 2, the one message (which input, named where, which output folder) and an unchanged
// disk (listing and content hashes of the scratch folder).
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/support/cli_scratch.hpp"

namespace studies_indirect_inputs_test {  // each test file in its own namespace: unity batches

namespace fs = std::filesystem;
using namespace clutchopt::testing;  // CliRun, CliScratch, SlurpFile, WriteTextFile

namespace {

// A copy of the repository's file `relative` at the same place under work/ (the committed
// results are read, never written).
void CopyFromRepository(const CliScratch& s, const std::string& relative) {
  fs::create_directories((s.work / relative).parent_path());
  fs::copy_file(fs::path(CLUTCHOPT_SOURCE_DIR) / relative, s.work / relative);
}

// The layout of the repository that the examples use: the fitted-diaphragm
// parameter file, the two fits it reads and the optimisation `design_from` reads, each in a
// folder clutchopt wrote (marked), so each folder is one clutchopt would replace.
void CopyFittedLayout(const CliScratch& s) {
  for (const char* file : {"studies/fit_downward_params.toml", "results/fit_diaphragms/.clutchopt-output",
                           "results/fit_diaphragms/downward_poly5/summary.json",
                           "results/fit_diaphragms/clamp_exp_tanh/summary.json",
                           "results/optimize_sizing_fitted/.clutchopt-output", "results/optimize_sizing_fitted/summary.json"})
    CopyFromRepository(s, file);
}

// A shipped study under work/studies/ with its `parameters_file` line removed, so that the
// inputs it reads are those its sections name.
void CopyStudyWithoutParametersFile(const CliScratch& s, const std::string& name) {
  std::string text = SlurpFile(fs::path(CLUTCHOPT_SOURCE_DIR) / "studies" / name);
  const auto line = text.find("parameters_file = ");
  REQUIRE(line != std::string::npos);
  text.erase(line, text.find('\n', line) + 1 - line);
  WriteTextFile(s.work / "studies" / name, text);
}

// "FILE:LINE" of the first line of work/FILE that contains `text` (the shipped files' comments
// may change; the test follows them).
std::string PlaceOf(const CliScratch& s, const std::string& file, const std::string& text) {
  const std::string content = SlurpFile(s.work / file);
  const auto at = content.find(text);
  REQUIRE(at != std::string::npos);
  return file + ":" + std::to_string(std::count(content.begin(), content.begin() + static_cast<std::ptrdiff_t>(at), '\n') + 1);
}

// A refusal: exit code 2 and exactly one line on stderr, the error.
void CheckOneError(const CliRun& run) {
  CHECK(run.exit_code == 2);
  CHECK(run.err.rfind("clutchopt: error: ", 0) == 0);
  CHECK(std::count(run.err.begin(), run.err.end(), '\n') == 1);
  CHECK(run.out.empty());
}

// `clutchopt ARGUMENTS` is refused in one error line (CheckOneError) that `err_matcher`
// matches, and writes nothing under work/.
template <class ErrMatcher>
void CheckRefusedInOneLine(const CliScratch& s, const std::string& arguments, const ErrMatcher& err_matcher) {
  CheckOneError(s.CheckRefused(arguments, err_matcher));
}

// A command line and the part of its refusal that names the input in the output folder.
struct InputRefusal {
  std::string arguments, message;
};

// Each command line is refused (CheckOneError) naming its input as one that replacing the
// output folder would delete, and writes nothing under work/.
void CheckEachRefusedForItsInput(const CliScratch& s, const std::vector<InputRefusal>& refusals) {
  for (const InputRefusal& c : refusals) {
    INFO(c.arguments);
    CheckRefusedInOneLine(s, c.arguments,
                          Catch::Contains(c.message) && Catch::Contains("which replacing the folder would delete"));
  }
}

const std::string kSurfaceAxes = "--x lever_angle_rad=0:0.3:5 --y spring.preload=0:5000:5";
const std::string kFit = "results/fit_diaphragms/downward_poly5/summary.json";

}  // namespace

TEST_CASE("issue 25: --out at the folder of the fits a --params file reads is refused", "[reliability][data-loss][indirect-inputs]") {
  CliScratch s("indirect");
  CopyFittedLayout(s);
  const auto before = s.Snapshot();
  const CliRun run = s.Cli("surface --params studies/fit_downward_params.toml " + kSurfaceAxes + " --out results/fit_diaphragms");
  CheckOneError(run);
  CHECK(run.err == "clutchopt: error: output folder 'results/fit_diaphragms': holds the input '" + kFit +
                       "' (named by " + PlaceOf(s, "studies/fit_downward_params.toml", "downward_poly5") + ": diaphragm_fit), which replacing the folder would "
                       "delete; allowed: an output folder that holds none of the files the command reads, directly or "
                       "named in another file: choose another output folder or move the input\n");
  CHECK(s.Snapshot() == before);

  // The same command into another folder runs: the refusal is about the folder only.
  REQUIRE(s.Cli("surface --params studies/fit_downward_params.toml " + kSurfaceAxes + " --out results/map").exit_code == 0);
  CHECK(fs::is_regular_file(s.work / "results/map/surface.csv"));
  CHECK(s.Snapshot().size() > before.size());
}

TEST_CASE("every command with --params refuses an output folder holding a file the parameter file names", "[reliability][data-loss][indirect-inputs]") {
  for (const std::string& command : {"surface " + kSurfaceAxes, std::string("simulate step"), std::string("upshift")}) {
    CliScratch s("indirect");
    CopyFittedLayout(s);
    // One fit, the second of the shipped pair: the refusal names whichever input lies in the folder.
    WriteTextFile(s.work / "studies/clamp_only.toml",
                  "# one fit\n\ndiaphragm_fit = \"../results/fit_diaphragms/clamp_exp_tanh/summary.json\"\n");
    // The folder however it is spelled: with ./ and doubled or trailing separators, absolute.
    for (const std::string& out : {std::string("results/fit_diaphragms"), std::string("./results//fit_diaphragms/"),
                                  (s.work / "results/fit_diaphragms").string()}) {
      INFO(command << " --out " << out);
      CheckRefusedInOneLine(s, command + " --params studies/clamp_only.toml --out '" + out + "'",
                            Catch::Contains("output folder '") &&
                                Catch::Contains("holds the input 'results/fit_diaphragms/clamp_exp_tanh/summary.json' "
                                                "(named by studies/clamp_only.toml:3: diaphragm_fit)"));
    }
  }
}

TEST_CASE("a fit named by --set diaphragm_fit is protected like one in a file", "[reliability][data-loss][indirect-inputs]") {
  CliScratch s("indirect");
  CopyFittedLayout(s);
  CheckRefusedInOneLine(s, "surface --set diaphragm_fit=" + kFit + " " + kSurfaceAxes + " --out results/fit_diaphragms",
                        Catch::Contains("output folder 'results/fit_diaphragms': holds the input '" + kFit +
                                        "' (named by --set diaphragm_fit), which replacing the folder would delete"));
}

TEST_CASE("a study's parameters_file and the fits it names are protected", "[reliability][data-loss][indirect-inputs]") {
  CliScratch s("indirect");
  CopyFittedLayout(s);
  const std::string surface = "[[surface]]\nname = \"map\"\n"
                              "x = { variable = \"lever_angle_rad\", from = 0.0, to = 0.2, points = 3 }\n"
                              "y = { variable = \"spring.preload\", from = 1000.0, to = 3000.0, points = 3 }\n";
  // Two levels: study -> parameters_file -> diaphragm_fit.
  WriteTextFile(s.work / "studies/fitted_map.toml", "name = \"fitted_map\"\nparameters_file = \"fit_downward_params.toml\"\n" + surface);
  // The fit in the study's own [parameters].
  WriteTextFile(s.work / "studies/table_map.toml",
                "name = \"table_map\"\n" + surface + "[parameters]\ndiaphragm_fit = \"../" + kFit + "\"\n");
  // The parameter file itself inside a clutchopt folder.
  WriteTextFile(s.work / "results/maps/.clutchopt-output", "{}\n");
  WriteTextFile(s.work / "results/maps/p.toml", "spring.preload = 3000.0\n");
  WriteTextFile(s.work / "studies/maps_params.toml", "name = \"maps\"\nparameters_file = \"../results/maps/p.toml\"\n" + surface);
  CheckEachRefusedForItsInput(s, {
    {"run studies/fitted_map.toml --out results/fit_diaphragms",
     "output folder 'results/fit_diaphragms': holds the input '" + kFit + "' (named by " +
         PlaceOf(s, "studies/fit_downward_params.toml", "downward_poly5") + ": diaphragm_fit)"},
    {"run studies/table_map.toml --out results/fit_diaphragms",
     "output folder 'results/fit_diaphragms': holds the input '" + kFit + "' (named by studies/table_map.toml:7: diaphragm_fit)"},
    {"run studies/maps_params.toml --out results/maps",
     "output folder 'results/maps': holds the input 'results/maps/p.toml' (named by "
     "studies/maps_params.toml:2: parameters_file)"},
    {"run studies/maps_params.toml",  // the default folder results/<name>
     "output folder 'results/maps': holds the input 'results/maps/p.toml'"},
  });
}

TEST_CASE("diaphragm_fit and design_from of [[montecarlo]], [[robust]] and [[sensitivity]] are protected", "[reliability][data-loss][indirect-inputs]") {
  CliScratch s("indirect");
  CopyFittedLayout(s);
  for (const char* study : {"montecarlo_fail_safe.toml", "robust_sizing.toml", "sensitivity_quasi_static.toml"})
    CopyStudyWithoutParametersFile(s, study);
  CheckEachRefusedForItsInput(s, {
    {"run studies/montecarlo_fail_safe.toml --out results/fit_diaphragms",
     "output folder 'results/fit_diaphragms': holds the input '" + kFit + "' (named by " +
         PlaceOf(s, "studies/montecarlo_fail_safe.toml", "downward_poly5") + ": montecarlo[1].diaphragm_fit)"},
    {"run studies/montecarlo_fail_safe.toml --out results/optimize_sizing_fitted",
     "output folder 'results/optimize_sizing_fitted': holds the input 'results/optimize_sizing_fitted/summary.json' "
     "(named by " + PlaceOf(s, "studies/montecarlo_fail_safe.toml", "design_from") + ": montecarlo[1].design_from.summary)"},
    {"run studies/robust_sizing.toml --out results/fit_diaphragms",
     "output folder 'results/fit_diaphragms': holds the input '" + kFit + "' (named by " +
         PlaceOf(s, "studies/robust_sizing.toml", "downward_poly5") + ": robust[1].diaphragm_fit)"},
    {"run studies/sensitivity_quasi_static.toml --out results/optimize_sizing_fitted",
     "output folder 'results/optimize_sizing_fitted': holds the input 'results/optimize_sizing_fitted/summary.json' "
     "(named by " + PlaceOf(s, "studies/sensitivity_quasi_static.toml", "design_from") +
         ": sensitivity[1].design_from.summary)"},
  });
}

TEST_CASE("a [[fit]] section's data in the output folder is refused", "[reliability][data-loss][indirect-inputs]") {
  CliScratch s("indirect");
  WriteTextFile(s.work / "results/fits/.clutchopt-output", "{}\n");
  CopyFromRepository(s, "data/diaphragm_downward.csv");
  fs::rename(s.work / "data/diaphragm_downward.csv", s.work / "results/fits/downward.csv");
  WriteTextFile(s.work / "fits.toml", "name = \"fits\"\n\n[[fit]]\nname = \"downward\"\ndata = \"results/fits/downward.csv\"\n"
                                      "direction_column = \"direction\"\n");
  CheckRefusedInOneLine(s, "run fits.toml",
                        Catch::Contains("output folder 'results/fits': holds the input 'results/fits/downward.csv' "
                                        "(named by fits.toml:5: fit[1].data)"));
}

TEST_CASE("an input in a folder a run on the target may delete is refused", "[reliability][data-loss][indirect-inputs]") {
  CliScratch s("indirect");
  // The study database's work folder and a staging folder of a killed run, both clutchopt's.
  WriteTextFile(s.work / "results/.maps.cases/clutchopt-work-folder.txt", "clutchopt\n");
  WriteTextFile(s.work / "results/.maps.cases/p.toml", "spring.preload = 3000.0\n");
  WriteTextFile(s.work / "results/.maps.partial-999999999/.clutchopt-output", "{}\n");
  WriteTextFile(s.work / "results/.maps.partial-999999999/p.toml", "spring.preload = 3000.0\n");
  for (const std::string folder : {".maps.cases", ".maps.partial-999999999"}) {
    INFO(folder);
    CheckRefusedInOneLine(
        s, "surface " + kSurfaceAxes + " --params results/" + folder + "/p.toml --out results/maps",
        Catch::Contains("output folder 'results/maps': the input 'results/" + folder + "/p.toml' lies in 'results/" +
                        folder + "', which a run on this folder may delete"));
  }
}

TEST_CASE("an input reached through a symbolic link into the output folder is refused", "[reliability][data-loss][indirect-inputs]") {
  CliScratch s("indirect");
  CopyFittedLayout(s);
  fs::create_directory_symlink("../results/fit_diaphragms/downward_poly5", s.work / "studies/linked_fit");
  WriteTextFile(s.work / "studies/linked.toml", "diaphragm_fit = \"linked_fit/summary.json\"\n");
  CheckRefusedInOneLine(
      s, "surface --params studies/linked.toml " + kSurfaceAxes + " --out results/fit_diaphragms",
      Catch::Contains("output folder 'results/fit_diaphragms': holds the input 'studies/linked_fit/summary.json' "
                      "(named by studies/linked.toml:1: diaphragm_fit)"));
}

TEST_CASE("an input reached through a link beside the output folder is refused", "[reliability][data-loss][indirect-inputs]") {
  // The link lies in the output folder's own parent: as written the input is below the link,
  // resolved it is in the folder (the review of 2026-12-24 found these replaced with exit 0).
  CliScratch s("indirect");
  CopyFittedLayout(s);
  fs::create_directory_symlink("fit_diaphragms", s.work / "results/lnkf");
  fs::create_symlink("fit_diaphragms/downward_poly5/summary.json", s.work / "results/fs.json");
  fs::copy_file(fs::path(CLUTCHOPT_SOURCE_DIR) / "data/diaphragm_downward.csv", s.work / "results/fit_diaphragms/m.csv");
  fs::create_symlink("fit_diaphragms/m.csv", s.work / "results/m_link.csv");
  const auto before = s.Snapshot();
  for (const std::string& input : {std::string("results/lnkf/downward_poly5/summary.json"), std::string("results/fs.json"),
                                   (s.work / "results/lnkf/downward_poly5/summary.json").string()}) {
    INFO(input);
    CheckRefusedInOneLine(s,
                          "surface --set diaphragm_fit=" + input + " " + kSurfaceAxes + " --out results/fit_diaphragms",
                          Catch::Contains("output folder 'results/fit_diaphragms': holds the input '" + input +
                                          "' (named by --set diaphragm_fit), which replacing the folder would delete"));
  }
  const CliRun fit = s.Cli("fit results/m_link.csv --out results/fit_diaphragms");
  CheckOneError(fit);
  CHECK_THAT(fit.err, Catch::Contains("holds the input 'results/m_link.csv'"));
  CHECK(s.Snapshot() == before);
}

TEST_CASE("an input beside the output folder, not in it, does not stop the run", "[reliability][data-loss][indirect-inputs]") {
  CliScratch s("indirect");
  CopyFittedLayout(s);
  // A sibling whose name starts like the target's, and the target's parent: neither is replaced.
  fs::rename(s.work / "results/fit_diaphragms", s.work / "results/fit_diaphragms_v2");
  WriteTextFile(s.work / "results/fit_diaphragms/.clutchopt-output", "{}\n");
  WriteTextFile(s.work / "results/p.toml", "diaphragm_fit = \"fit_diaphragms_v2/downward_poly5/summary.json\"\n");
  const CliRun run = s.Cli("surface --params results/p.toml " + kSurfaceAxes + " --out results/fit_diaphragms");
  CHECK(run.exit_code == 0);
  CHECK(fs::is_regular_file(s.work / "results/fit_diaphragms/surface.csv"));
  CHECK(fs::is_regular_file(s.work / "results/fit_diaphragms_v2/downward_poly5/summary.json"));
}

}  // namespace studies_indirect_inputs_test
