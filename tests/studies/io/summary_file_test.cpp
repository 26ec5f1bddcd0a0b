// studies/io/summary_file.hpp through the `clutchopt` executable: a summary.json that a
// parameter file (`diaphragm_fit`) or a study (a [[montecarlo]] section's `diaphragm_fit`
// and `design_from`) refers to is bounded and checked before it is used. Oversized, deeply
// nested, malformed or wrongly typed summaries are refused with exit 2 and one
// "FILE:LINE: FIELD: PATH: ..." message; nothing is written, nothing crashes and nothing is
// sized by the file's content (the former code exited 1 with a JSON library exception, `stoi`
// or "out of memory" for some of these).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/support/clutchopt_cli.hpp"
#include "tests/support/temporary_directory.hpp"

namespace studies_summary_file_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

namespace fs = std::filesystem;
using namespace clutchopt::testing;  // ReadTextFile, RunClutchopt, TemporaryDirectory

namespace {

void WriteText(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// Every file and folder below `folder` with its content ("<dir>" for folders, the target
// for symbolic links: one points at /dev/zero, which must not be read).
std::map<std::string, std::string> Snapshot(const fs::path& folder) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    const std::string name = fs::relative(entry.path(), folder).string();
    if (entry.is_symlink())
      files[name] = "<link " + fs::read_symlink(entry.path()).string() + ">";
    else
      files[name] = entry.is_directory() ? "<dir>" : ReadTextFile(entry.path());
  }
  return files;
}

// The shipped downward poly5 fit summary (a converged `clutchopt fit`), with `parameters`
// and `covariance.matrix` replaced when given (JSON text).
std::string FitSummary(const std::string& parameters = "", const std::string& matrix = "") {
  nlohmann::ordered_json summary =
      nlohmann::ordered_json::parse(ReadTextFile(CLUTCHOPT_SOURCE_DIR "/results/fit_diaphragms/downward_poly5/summary.json"));
  if (!parameters.empty()) summary["parameters"] = nlohmann::ordered_json::parse(parameters);
  if (!matrix.empty()) summary["covariance"]["matrix"] = nlohmann::ordered_json::parse(matrix);
  return summary.dump(1);
}

// FitSummary() with `key` set to the JSON text `value`, or removed when `value` is "".
std::string FitSummaryWith(const std::string& key, const std::string& value) {
  nlohmann::ordered_json summary = nlohmann::ordered_json::parse(FitSummary());
  if (value.empty()) summary.erase(key);
  else summary[key] = nlohmann::ordered_json::parse(value);
  return summary.dump(1);
}

const char* kMonteCarloStudy =
    "name = \"mc\"\n"
    "[[montecarlo]]\n"
    "name = \"m\"\n"
    "samples = 10\n"
    "diaphragm_fit = \"fit.json\"\n"
    "outputs = [\"min_fail_safe_margin_N\"]\n";

// Runs ARGUMENTS in `folder`; checks exit 2, one error line holding `expected`, and that
// the folder is exactly as before.
void CheckRefused(const TemporaryDirectory& folder, const std::string& arguments, const std::string& expected) {
  const auto before = Snapshot(folder.path());
  const auto run = RunClutchopt(arguments, folder.path());
  INFO(run.stderr_text);
  CHECK(run.exit_code == 2);
  CHECK(run.stderr_text.find(expected) != std::string::npos);
  CHECK(run.stderr_text.rfind("clutchopt: error: ", 0) == 0);
  CHECK(run.stderr_text.find('\n') == run.stderr_text.size() - 1);  // one line
  CHECK(Snapshot(folder.path()) == before);
}

}  // namespace

TEST_CASE("a parameter file's diaphragm_fit summary is bounded and checked", "[summary_file]") {
  TemporaryDirectory folder("summary_file");
  WriteText(folder / "p.toml", "diaphragm_fit = \"fit.json\"\n");
  const std::string params = "params --params p.toml";

  SECTION("a well-formed summary is accepted") {
    WriteText(folder / "fit.json", FitSummary());
    const auto run = RunClutchopt(params, folder.path());
    CHECK(run.exit_code == 0);
    CHECK(run.stdout_text.find("piston_force_c5") != std::string::npos);
  }
  SECTION("a converged status with an R² no converged fit has (a hand-edited summary)") {
    for (const std::string r_squared : {"-0.5", "1.5", "null", "\"0.9\""}) {
      INFO(r_squared);
      WriteText(folder / "fit.json", FitSummaryWith("r_squared", r_squared));
      CheckRefused(folder, params, "p.toml:1: diaphragm_fit: fit.json: r_squared: " + r_squared +
                                       "; allowed a number in [0, 1] for status \"converged\" (a fit below 0 has status "
                                       "\"worse than the mean\"); refit, or restore the file the fit wrote");
    }
    WriteText(folder / "fit.json", FitSummaryWith("r_squared", ""));
    CheckRefused(folder, params, "p.toml:1: diaphragm_fit: fit.json: r_squared: missing; allowed a number in [0, 1]");
  }
  SECTION("larger than the limit") {
    WriteText(folder / "fit.json", R"({"kind": "fit", "pad": ")" + std::string(4u << 20, 'x') + "\"}");
    CheckRefused(folder, params, "p.toml:1: diaphragm_fit: fit.json: " + std::to_string(26 + (4u << 20)) + " bytes; allowed at most 4194304 bytes");
  }
  SECTION("nested 100 000 deep") {
    WriteText(folder / "fit.json", std::string(100000, '[') + std::string(100000, ']'));
    CheckRefused(folder, params, "p.toml:1: diaphragm_fit: fit.json: JSON nested deeper than 64 levels; allowed at most 64");
  }
  SECTION("a folder or a device instead of a file") {
    fs::create_directory(folder / "fit.json");
    CheckRefused(folder, params, "p.toml:1: diaphragm_fit: fit.json: not a regular file (a folder)");
    fs::remove(folder / "fit.json");
    fs::create_symlink("/dev/zero", folder / "fit.json");
    CheckRefused(folder, params, "p.toml:1: diaphragm_fit: fit.json: not a regular file (a device, pipe or socket)");
  }
  SECTION("not JSON") {
    WriteText(folder / "fit.json", R"({"kind": "fit", "status": )");
    CheckRefused(folder, params, "p.toml:1: diaphragm_fit: fit.json: not valid JSON: ");
  }
  SECTION("fields of the wrong type") {
    // "kind": 5 escaped as nlohmann's type_error with exit 1 before.
    WriteText(folder / "fit.json", R"({"kind": 5, "status": "converged", "model_diaphragm": {}})");
    CheckRefused(folder, params, "p.toml:1: diaphragm_fit: fit.json: not a fit summary");
    WriteText(folder / "fit.json", R"({"kind": "fit", "status": true, "model_diaphragm": {}})");
    CheckRefused(folder, params, "p.toml:1: diaphragm_fit: fit.json: the fit did not converge");
    WriteText(folder / "fit.json", "[1, 2]");
    CheckRefused(folder, params, "p.toml:1: diaphragm_fit: fit.json: not a fit summary");
    WriteText(folder / "fit.json", R"({"kind": "fit", "status": "converged", "r_squared": 0.99, "model_diaphragm": {"piston_force_c1": "1"}})");
    CheckRefused(folder, params, "fit.json: model_diaphragm.piston_force_c1: \"1\" is not a finite number");
  }
}

TEST_CASE("a montecarlo section's diaphragm_fit summary is bounded and checked", "[summary_file]") {
  TemporaryDirectory folder("summary_file_mc");
  WriteText(folder / "mc.toml", kMonteCarloStudy);
  const std::string run_study = "run mc.toml --out out";
  const std::string where = "mc.toml:5: montecarlo[1].diaphragm_fit: fit.json: ";

  SECTION("a well-formed summary is accepted") {
    WriteText(folder / "fit.json", FitSummary());
    const auto run = RunClutchopt(run_study, folder.path());
    CHECK(run.exit_code == 0);
    CHECK(fs::exists(folder / "out/m/summary.json"));
  }
  SECTION("a fit worse than the mean, and a converged one with R² below 0") {
    std::string worse = FitSummaryWith("r_squared", "-0.25");
    worse.replace(worse.find("\"status\": \"converged\""), 21, "\"status\": \"worse than the mean\"");
    WriteText(folder / "fit.json", worse);
    CheckRefused(folder, run_study, where + "the fit is worse than the mean (status \"worse than the mean\": R² = -0.25 < 0, its "
                                            "curve predicts the forces worse than their mean does); refit (another form or "
                                            "degree) before sampling from it");
    WriteText(folder / "fit.json", FitSummaryWith("r_squared", "-0.25"));
    CheckRefused(folder, run_study, where + "r_squared: -0.25; allowed a number in [0, 1] for status \"converged\"");
  }
  SECTION("more parameters than any fit form has, before anything is sized by them") {
    // 60 000 parameters and 60 000 empty covariance rows (1 MB): the former code sized a
    // 60 000 x 60 000 matrix from them and ran out of memory.
    std::string parameters = "[", matrix = "[";
    for (int k = 0; k < 60000; ++k) {
      parameters += std::string(k ? "," : "") + R"({"name":"c1","value":1})";
      matrix += std::string(k ? "," : "") + "[]";
    }
    WriteText(folder / "fit.json", FitSummary(parameters + "]", matrix + "]"));
    CheckRefused(folder, run_study, where + "parameters: 60000 entries; allowed at most 11");
  }
  SECTION("a coefficient name too long for an integer") {
    // std::stoi threw out_of_range (exit 1, "stoi") before.
    WriteText(folder / "fit.json", FitSummary(R"([{"name": "c99999999999", "value": 1.0}])", "[[1.0]]"));
    CheckRefused(folder, run_study, where + "parameter 'c99999999999' is not a polynomial coefficient c0..c10");
  }
  SECTION("covariance.available of the wrong type") {
    std::string text = FitSummary();
    text.replace(text.find("\"available\": true"), 17, "\"available\": \"yes\"");
    REQUIRE(text.find("\"available\": \"yes\"") != std::string::npos);
    WriteText(folder / "fit.json", text);
    CheckRefused(folder, run_study, where + "the fit has no parameter covariance");
  }
  SECTION("nested 100 000 deep") {
    std::string deep;
    for (int k = 0; k < 100000; ++k) deep += R"({"a": )";
    WriteText(folder / "fit.json", deep);
    CheckRefused(folder, run_study, where + "JSON nested deeper than 64 levels");
  }
}

TEST_CASE("a design_from summary of the wrong shape is refused", "[summary_file]") {
  TemporaryDirectory folder("summary_file_design");
  WriteText(folder / "dp.toml",
            "name = \"dp\"\n"
            "[[montecarlo]]\n"
            "name = \"m\"\n"
            "samples = 10\n"
            "design_from = { summary = \"opt.json\" }\n"
            "tolerances = [ { parameter = \"spring.preload\", sd_percent = 1.0 } ]\n"
            "outputs = [\"min_fail_safe_margin_N\"]\n");
  // A top-level array escaped as nlohmann's "cannot use value() with array" (exit 1) before.
  WriteText(folder / "opt.json", "[1]");
  CheckRefused(folder, "run dp.toml --out out", "dp.toml:5: montecarlo[1].design_from.summary: opt.json: not an optimisation summary");
  WriteText(folder / "opt.json", R"({"kind": "optimize", "feasible": "yes"})");
  CheckRefused(folder, "run dp.toml --out out", "opt.json: the optimisation found no feasible optimum");
}

}  // namespace studies_summary_file_test
