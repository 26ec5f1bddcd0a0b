// The [[report]] section through the executable: claims read from the summaries of earlier
// sections (expected values are the numbers the test writes into the study file, not what
// the code computes), verdicts, a changed study changing the report, every link resolving,
// and bad specs refused with exit 2, one message and nothing written.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/clutchopt_cli.hpp"
#include "tests/support/temporary_directory.hpp"

namespace studies_report_section_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

namespace fs = std::filesystem;
using namespace clutchopt::testing;  // CheckRunRefused, CommandResult, ReadTextFile, RunClutchopt, TemporaryDirectory, TextLines

namespace {

// A small quasi-static surface (preload from `preload_from_N` to 5000 N) and a report on it.
std::string Study(double preload_from_N, const std::string& claims) {
  std::ostringstream s;
  s << "name = \"paper\"\n"
       "[[surface]]\nname = \"aid\"\noutput = \"aiding_force_N\"\n"
       "x = { variable = \"lever_angle_rad\", from = 0.0, to = 0.2, points = 5 }\n"
       "y = { variable = \"spring.preload\", from = " << preload_from_N << ", to = 5000.0, points = 3 }\n"
       "[[report]]\nname = \"report\"\ntitle = \"Test report\"\n" << claims;
  return s.str();
}

const char* kClaims =
    "[[report.claim]]\ngroup = \"Ranges\"\nclaim = \"the angle range ends at 0.2 rad\"\npaper = 0.2\nunit = \"rad\"\n"
    "model = \"aid#/x/to\"\nagree_within = 1e-12\nimages = [\"aid/surface.png\"]\n"
    "[[report.claim]]\ngroup = \"Ranges\"\nclaim = \"the preload grows to five times its start\"\npaper = 4.0\nunit = \"1\"\n"
    "model = \"aid#/y/to\"\nversus = \"aid#/y/from\"\nas = \"change\"\nagree_within_percent = 1\n"
    "[[report.claim]]\ngroup = \"Made to differ\"\nclaim = \"the angle range ends at 2 rad\"\npaper = 2.0\nunit = \"rad\"\n"
    "model = \"aid#/x/to\"\nagree_within = 0.1\nwhy = \"the test asks for 0.2 rad\"\n";

}  // namespace

TEST_CASE("report: claims from earlier summaries, verdicts, links that resolve, and a changed study changes it", "[report]") {
  const TemporaryDirectory folder("report_claims");
  std::ofstream(folder.path() / "paper.toml") << Study(1000.0, kClaims);
  REQUIRE(RunClutchopt("run paper.toml --out out", folder.path()).exit_code == 0);
  const std::string report = ReadTextFile(folder.path() / "out" / "REPORT.md");
  INFO(report);
  CHECK(report.find("# Test report") != std::string::npos);
  CHECK(report.find("**3 claims: 2 agree with the paper, 1 differ.**") != std::string::npos);
  CHECK(report.find("| the angle range ends at 0.2 rad | 0.2 rad | 0.2 rad |") != std::string::npos);
  // 5000 / 1000 - 1 = +400 %.
  CHECK(report.find("| the preload grows to five times its start | +400.0 % | +400.0 % | ±4.0 % | agrees |") != std::string::npos);
  CHECK(report.find("| the angle range ends at 2 rad | 2 rad | 0.2 rad | ±0.1 rad | **differs** (1) |") != std::string::npos);
  CHECK(report.find("1. the angle range ends at 2 rad: the test asks for 0.2 rad") != std::string::npos);
  // Every link and image of the report resolves relative to it.
  int links = 0;
  for (auto at = report.find("]("); at != std::string::npos; at = report.find("](", at + 2), ++links) {
    const auto end = report.find(')', at);
    REQUIRE(end != std::string::npos);
    CHECK(fs::is_regular_file(folder.path() / "out" / report.substr(at + 2, end - at - 2)));
  }
  CHECK(links == 1);
  std::ifstream summary_file(folder.path() / "out" / "report" / "summary.json");
  const auto summary = nlohmann::json::parse(summary_file);
  CHECK(summary["agree"] == 2);
  CHECK(summary["differ"] == 1);
  CHECK(summary["claim_list"][1]["model"].get<double>() == Approx(4.0).epsilon(1e-15));

  // The same study from a preload of 2500 N: the change becomes 5000 / 2500 - 1 = +100 %.
  std::ofstream(folder.path() / "paper.toml") << Study(2500.0, kClaims);
  REQUIRE(RunClutchopt("run paper.toml --out out", folder.path()).exit_code == 0);
  const std::string changed = ReadTextFile(folder.path() / "out" / "REPORT.md");
  CHECK(changed.find("| the preload grows to five times its start | +400.0 % | +100.0 % | ±4.0 % | **differs** (1) |") !=
        std::string::npos);
  CHECK(changed.find("1. the preload grows to five times its start: no reason given in the study file.") != std::string::npos);
}

TEST_CASE("report: bad claims are refused with exit 2, one message naming the field, and nothing written", "[report]") {
  const TemporaryDirectory folder("report_bad");
  const std::string claim = "[[report.claim]]\ngroup = \"g\"\nclaim = \"c\"\npaper = 1.0\nunit = \"1\"\n";
  const struct {
    std::string claims;
    std::string message;
  } bad[] = {
      {claim + "model = \"nowhere#/x/to\"\nagree_within = 0.1\n",
       "paper.toml:15: report[1].claim[1].model: 'nowhere' is no section before this report; allowed: aid"},
      {claim + "model = \"aid/x/to\"\nagree_within = 0.1\n", "report[1].claim[1].model: 'aid/x/to' is not FOLDER#/json/pointer"},
      {claim + "model = \"aid#/x/to\"\n", "report[1].claim[1]: give exactly one of agree_within (in unit) and agree_within_percent"},
      {claim + "model = \"aid#/x/to\"\nversus = \"aid#/x/from\"\nagree_within = 0.1\n",
       "report[1].claim[1].versus: given, but as = \"value\" uses the model alone"},
      {claim + "model = \"aid#/x/to\"\nas = \"ratio\"\nagree_within = 0.1\n", "report[1].claim[1].versus: missing"},
      {claim + "model = \"aid#/x/to\"\nas = \"sum\"\nagree_within = 0.1\n", "report[1].claim[1].as: 'sum'; expected value, ratio or change"},
      {"[[report.claim]]\ngroup = \"g\"\nclaim = \"c\"\nunit = \"N\"\nmodel = \"aid#/x/to\"\nagree_within = 0.1\n",
       "paper.toml:10: report[1].claim[1].paper: missing; the paper's number (in unit) is required, allowed [-1000000000000, 1000000000000] N\n"},
      {"[[report.claim]]\ngroup = \"g\"\nclaim = \"c\"\npaper = 1.0\nunit = \"1\"\nagree_within = 0.1\n",
       "paper.toml:10: report[1].claim[1].model: missing; a string is required\n"},
      {claim + "model = \"aid#/x/to\"\nagree_within = 0.1\nimages = [\"../secret.png\"]\n",
       "report[1].claim[1].images: expected a path inside the study's output"},
      {"", "report[1].claim: a report needs at least one [[report[1].claim]]"},
      // The claim's field list: each range, the unit of the claim shown ("1": none).
      {claim + "model = \"aid#/x/to\"\nagree_within = -0.1\n",
       "paper.toml:16: report[1].claim[1].agree_within: -0.1 is out of range; allowed [0, 1000000000000]\n"},
      {claim + "model = \"aid#/x/to\"\nagree_within_percent = 100.5\n",
       "paper.toml:16: report[1].claim[1].agree_within_percent: 100.5 is out of range; allowed [0, 100] %\n"},
      {claim + "model = \"aid#/x/to\"\nagree_within = 0.1\nscale = -2e12\n",
       "paper.toml:17: report[1].claim[1].scale: -2000000000000 is out of range; allowed [-1000000000000, 1000000000000]\n"},
      {claim + "model = \"aid#/x/to\"\nagree_within = 0.1\nscale = 0.0\n", "paper.toml:17: report[1].claim[1].scale: 0; allowed: any non-zero factor"},
      {"[[report.claim]]\ngroup = \"g\"\nclaim = \"c\"\npaper = 2e12\nunit = \"N\"\nmodel = \"aid#/x/to\"\nagree_within = 0.1\n",
       "paper.toml:13: report[1].claim[1].paper: 2000000000000 is out of range; allowed [-1000000000000, 1000000000000] N\n"},
      {claim + "model = \"aid#/x/to\"\nagree_within = 0.1\nagree = 1\n",
       "paper.toml:17: report[1].claim[1].agree: unknown key; expected one of: group, claim, paper_text, unit, model, versus, as, why, "
       "images, paper, scale, agree_within, agree_within_percent"},
      {claim + "model = \"aid#/x/to\"\nagree_within = 0.1\n[[report]]\nname = \"again\"\n" + claim +
           "model = \"aid#/x/to\"\nagree_within = 0.1\n",
       "allowed: one (it writes REPORT.md at the study's root)"},
      // Found only once the surface has run: still nothing is written.
      {claim + "model = \"aid#/no/such/value\"\nagree_within = 0.1\n", "report[1].claim[1]: aid/summary.json has nothing at /no/such/value"},
      {claim + "model = \"aid#/x/to\"\nversus = \"aid#/x/from\"\nas = \"ratio\"\nagree_within = 0.1\n",
       "report[1].claim[1]: versus is 0; a ratio or change needs a non-zero reference"},
      {claim + "model = \"aid#/x/variable\"\nagree_within = 0.1\n", "aid/summary.json/x/variable is \"lever_angle_rad\", not a finite number"},
      {claim + "model = \"aid#/x/to\"\nagree_within = 0.1\nimages = [\"aid/missing.png\"]\n",
       "report[1].claim[1].images: 'aid/missing.png' was not written by this study"},
  };
  for (const auto& c : bad) {
    std::ofstream(folder.path() / "paper.toml") << Study(0.0, c.claims);
    INFO(c.claims);
    CheckRunRefused(folder.path(), "paper.toml", c.message);
  }
}

TEST_CASE("report: the committed results/paper/REPORT.md has every claim of studies/paper.toml and its links resolve", "[report]") {
  const fs::path source(CLUTCHOPT_SOURCE_DIR);
  const std::string report = ReadTextFile(source / "results" / "paper" / "REPORT.md");
  REQUIRE_FALSE(report.empty());
  std::istringstream study(ReadTextFile(source / "studies" / "paper.toml"));
  int claims = 0;
  for (std::string line; std::getline(study, line);) {
    const std::string key = "claim = \"";
    if (line.rfind(key, 0) != 0) continue;
    const std::string claim = line.substr(key.size(), line.rfind('"') - key.size());
    INFO(claim);
    CHECK(report.find("| " + claim + " | ") != std::string::npos);
    ++claims;
  }
  CHECK(claims >= 15);
  CHECK(report.find("**" + std::to_string(claims) + " claims: ") != std::string::npos);
  int links = 0;
  for (auto at = report.find("]("); at != std::string::npos; at = report.find("](", at + 2), ++links) {
    const auto end = report.find(')', at);
    REQUIRE(end != std::string::npos);
    const std::string target = report.substr(at + 2, end - at - 2);
    INFO(target);
    CHECK(fs::is_regular_file(source / "results" / "paper" / target));
  }
  CHECK(links > 0);
}

TEST_CASE("report: a claim's settings at each end of their ranges are accepted", "[report]") {
  const TemporaryDirectory folder("report_ends");
  const std::string head = "[[report.claim]]\ngroup = \"Ends\"\nunit = \"rad\"\nmodel = \"aid#/x/to\"\n";
  const std::string claims = head + "claim = \"c1\"\npaper = 1e12\nscale = 1e12\nagree_within = 1e12\n" +
                             head + "claim = \"c2\"\npaper = -1e12\nscale = -1e12\nagree_within = 0.0\n" +
                             head + "claim = \"c3\"\npaper = 0.2\nagree_within_percent = 0.0\n" +
                             head + "claim = \"c4\"\npaper = 0.2\nagree_within_percent = 100.0\n";
  std::ofstream(folder.path() / "paper.toml") << Study(1000.0, claims);
  const CommandResult run = RunClutchopt("run paper.toml --out out", folder.path());
  INFO(run.stderr_text);
  REQUIRE(run.exit_code == 0);
  // c1: 0.2 x 1e12 = 2e11 is within 1e12 of 1e12; c2: -2e11 is not within 0 of -1e12;
  // c3, c4: 0.2 rad exactly.
  CHECK(ReadTextFile(folder.path() / "out" / "REPORT.md").find("**4 claims: 3 agree with the paper, 1 differ.**") != std::string::npos);
}

namespace {

// A holding point at 3000 N and a report with a calibrated column read from calibration.json
// (written by the test as an optimisation's summary would be: Kb and Km of its optimum).
std::string CalibratedStudy(const std::string& calibrated, const std::string& extra_sections = "") {
  return "name = \"paper\"\n"
         "[[quasi_static]]\nname = \"hold\"\nat = { normal_force_N = 3000.0 }\n" + extra_sections +
         "[[report]]\nname = \"report\"\ntitle = \"Calibrated report\"\n" + calibrated +
         "[[report.claim]]\ngroup = \"Motor\"\nclaim = \"back-EMF constant\"\npaper = 0.131\nunit = \"V*s/rad\"\n"
         "model = \"hold#/parameters/fields/motor.back_emf_constant/value\"\nagree_within = 1e-12\n"
         "[[report.claim]]\ngroup = \"Motor\"\nclaim = \"torque constant\"\npaper = 0.09\nunit = \"N*m/A\"\n"
         "model = \"hold#/parameters/fields/motor.torque_constant/value\"\nagree_within = 1e-12\nwhy = \"Table 3 says 0.131\"\n"
         "[[report.claim]]\ngroup = \"Holding\"\nclaim = \"engaging torque at 3000 N\"\npaper = 0.3\nunit = \"N*m\"\n"
         "model = \"hold#/outputs/motor_torque_engaging_Nm\"\nagree_within_percent = 5\n"
         "[[report.claim]]\ngroup = \"Holding\"\nclaim = \"engaging current at 3000 N\"\npaper = 3.3\nunit = \"A\"\n"
         "model = \"hold#/outputs/motor_current_engaging_A\"\nagree_within_percent = 5\n";
}

const char* kCalibratedKey =
    "calibrated = { label = \"calibrated motor\", design_from = { summary = \"calibration.json\", section = \"response_times\" } }\n";

// An optimisation's summary as `clutchopt run` writes it, reduced to what design_from reads.
std::string CalibrationSummary(double back_emf_constant, double torque_constant, bool feasible = true,
                               const std::string& section = "response_times", const std::string& first_variable = "motor.back_emf_constant") {
  nlohmann::json variables = nlohmann::json::array();
  variables.push_back({{"name", first_variable}, {"value", back_emf_constant}});
  variables.push_back({{"name", "motor.torque_constant"}, {"value", torque_constant}});
  nlohmann::json optimize = {{"kind", "optimize"}, {"name", section}, {"feasible", feasible}, {"objective", 0.0348},
                             {"results", nlohmann::json::array({{{"algorithm", "ipopt"}, {"feasible", feasible}, {"objective", 0.0348},
                                                                  {"variables", variables}}})}};
  return nlohmann::json{{"kind", "study"}, {"sections", nlohmann::json::array({optimize})}}.dump(2);
}

}  // namespace

TEST_CASE("report: the calibrated column is every claim again with the calibrated constants, the first column unchanged", "[report]") {
  const TemporaryDirectory folder("report_calibrated");
  // Kb and Km of the calibration: 0.05 V s/rad and 0.09 N m/A (the paper's Table 3: 0.131 both).
  const double kb = 0.05, km = 0.09, km_table3 = 0.131;
  std::ofstream(folder.path() / "calibration.json") << CalibrationSummary(kb, km);
  std::ofstream(folder.path() / "paper.toml") << CalibratedStudy(kCalibratedKey);
  const CommandResult run = RunClutchopt("run paper.toml --out out", folder.path());
  INFO(run.stderr_text);
  REQUIRE(run.exit_code == 0);
  const std::string report = ReadTextFile(folder.path() / "out" / "REPORT.md");
  INFO(report);
  std::ifstream summary_file(folder.path() / "out" / "report" / "summary.json");
  const auto summary = nlohmann::json::parse(summary_file);
  const auto& claims = summary["claim_list"];
  // The constants themselves, as the sections that ran again recorded them.
  CHECK(claims[0]["model"].get<double>() == km_table3);
  CHECK(claims[0]["agree"] == true);
  CHECK(claims[0]["calibrated_model"].get<double>() == kb);
  CHECK(claims[0]["calibrated_agree"] == false);
  CHECK(claims[1]["model"].get<double>() == km_table3);
  CHECK(claims[1]["calibrated_model"].get<double>() == km);
  CHECK(claims[1]["agree"] == false);
  CHECK(claims[1]["calibrated_agree"] == true);
  // Quasi-statically the motor torque is set by the forces alone (no Kb, no Km in it), and the
  // current is torque / Km: the calibrated current is the Table 3 current x 0.131 / 0.09.
  const double torque = claims[2]["model"].get<double>();
  CHECK(claims[2]["calibrated_model"].get<double>() == Approx(torque).epsilon(1e-12));
  CHECK(claims[3]["model"].get<double>() == Approx(torque / km_table3).epsilon(1e-12));
  CHECK(claims[3]["calibrated_model"].get<double>() == Approx(torque / km).epsilon(1e-12));
  CHECK(summary["agree"] == 2);  // back-EMF constant and torque (0.295 N m); the current 0.295 / 0.131 = 2.25 A is not 3.3 A
  CHECK(claims[3]["agree"] == false);
  CHECK(claims[3]["calibrated_agree"] == true);
  CHECK(summary["calibrated"]["agree"] == 3);  // torque constant, torque, and the current 0.295 / 0.09 = 3.28 A within 5 % of 3.3 A
  CHECK(summary["calibrated"]["values"]["motor.back_emf_constant"].get<double>() == kb);
  CHECK(summary["calibrated"]["sections_run_again"] == nlohmann::json::array({"hold"}));
  // The section ran a second time with the calibrated motor, and its summary says where the values come from.
  std::ifstream again_file(folder.path() / "out" / "report" / "calibrated" / "hold" / "summary.json");
  REQUIRE(again_file);
  const auto again = nlohmann::json::parse(again_file);
  CHECK(again["parameters"]["fields"]["motor.back_emf_constant"]["value"].get<double>() == kb);
  CHECK(again["parameters"]["fields"]["motor.torque_constant"]["value"].get<double>() == km);
  CHECK(again["parameters"]["fields"]["motor.back_emf_constant"]["set_by"].get<std::string>().find("calibration.json") != std::string::npos);
  CHECK(again["parameters"]["fields"]["motor.coil_resistance"]["set_by"] == "default");
  // The first column's section ran with Table 3.
  std::ifstream first_file(folder.path() / "out" / "hold" / "summary.json");
  CHECK(nlohmann::json::parse(first_file)["parameters"]["fields"]["motor.back_emf_constant"]["value"].get<double>() == km_table3);
  // The tables: the first column as without calibration, the calibrated value and verdict beside it.
  CHECK(report.find("| claim | paper | model | tolerance | verdict | calibrated motor | verdict |") != std::string::npos);
  CHECK(report.find("| back-EMF constant | 0.131 V*s/rad | 0.131 V*s/rad | ±1e-12 V*s/rad | agrees | 0.05 V*s/rad | **differs** |") !=
        std::string::npos);
  CHECK(report.find("| torque constant | 0.09 N*m/A | 0.131 N*m/A | ±1e-12 N*m/A | **differs** (1) | 0.09 N*m/A | agrees |") !=
        std::string::npos);
  CHECK(report.find("**4 claims: 2 agree with the paper, 2 differ.**") != std::string::npos);
  CHECK(report.find("Where the first column differs:\n1. torque constant: Table 3 says 0.131") != std::string::npos);
  CHECK(report.find("**With the calibrated motor: 3 agree, 1 differ.**") != std::string::npos);
  CHECK(report.find("motor.back_emf_constant = 0.05 V*s/rad, motor.torque_constant = 0.09 N*m/A") != std::string::npos);
  CHECK(report.find("Differ with the first column's parameters and agree with the calibrated ones (2):\n\n- Motor: torque constant") !=
        std::string::npos);
  CHECK(report.find("Agree with the first column's parameters and differ with the calibrated ones (1):\n\n- Motor: back-EMF constant") !=
        std::string::npos);
  const std::string csv = ReadTextFile(folder.path() / "out" / "report" / "claims.csv");
  CHECK(csv.rfind("group,claim,paper,paper_text,unit,model,tolerance,agree,model_source,versus_source,why,calibrated_model,calibrated_agree\n", 0) == 0);
  CHECK(csv.find(",0.05,false\n") != std::string::npos);
}

TEST_CASE("report: a missing or bad calibration input is refused with exit 2 before anything runs", "[report]") {
  const TemporaryDirectory folder("report_calibrated_bad");
  const std::string doe = "[[doe]]\nname = \"grid\"\nmethod = \"full-factorial\"\n"
                          "factors = [ { parameter = \"spring.preload\", from = 2000.0, to = 5000.0, levels = 2 } ]\n"
                          "outputs = [\"aiding_force_N\"]\n";
  const std::string doe_claim = "[[report.claim]]\ngroup = \"g\"\nclaim = \"c\"\npaper = 1.0\nunit = \"1\"\n"
                                "model = \"grid#/outputs/aiding_force_N/max\"\nagree_within = 1.0\n";
  const struct {
    std::string calibration;  // calibration.json; empty: none
    std::string key;
    std::string extra_sections;
    std::string claims;
    std::string message;
  } bad[] = {
      {"", kCalibratedKey, "", "",
       "report[1].calibrated.design_from.summary: calibration.json: cannot open the file"},
      {"{ not json", kCalibratedKey, "", "", "report[1].calibrated.design_from.summary: calibration.json: not valid JSON"},
      {CalibrationSummary(0.05, 0.09, true, "other"), kCalibratedKey, "", "", "no optimize section 'response_times'; optimize sections: other"},
      {CalibrationSummary(0.05, 0.09, false), kCalibratedKey, "", "", "the optimisation found no feasible optimum"},
      {CalibrationSummary(0.05, 0.09, true, "response_times", "motor.nonsense"), kCalibratedKey, "", "",
       "variable 'motor.nonsense' is not a model parameter"},
      {CalibrationSummary(-0.05, 0.09), kCalibratedKey, "", "", "report[1].calibrated.design_from: the design is invalid"},
      {CalibrationSummary(0.05, 0.09), "calibrated = { label = \"x\" }\n", "", "", "report[1].calibrated.design_from: missing"},
      {CalibrationSummary(0.05, 0.09), "calibrated = { design_from = { summary = \"calibration.json\" }, design = { \"motor.back_emf_constant\" = 0.1 } }\n",
       "", "", "report[1].calibrated.design: unknown key; expected one of: label, design_from"},
      {CalibrationSummary(0.05, 0.09), kCalibratedKey, doe, doe_claim,
       "report[1].calibrated: the claims read 'grid', a [[doe]] section of many cases, which cannot run a second time"},
  };
  for (const auto& c : bad) {
    fs::remove(folder.path() / "calibration.json");
    if (!c.calibration.empty()) std::ofstream(folder.path() / "calibration.json") << c.calibration;
    std::ofstream(folder.path() / "paper.toml") << CalibratedStudy(c.key, c.extra_sections) + c.claims;
    INFO(c.key << c.calibration);
    CheckRunRefused(folder.path(), "paper.toml", c.message);
  }
}

namespace {

// The cells of a Markdown table row "| a | b \| c |": split at each '|' without a backslash
// before it (GitHub's rule: "\|" is a '|' inside a cell, even in a code span).
std::vector<std::string> RowCells(const std::string& row) {
  std::vector<std::string> cells;
  std::string cell;
  // As GitHub's tables split a row: a backslash escapes the character after it (so "\\\\|"
  // is an escaped backslash and then a bar that ends the cell), any other '|' ends the cell.
  for (std::size_t k = 1; k < row.size(); ++k) {  // after the leading '|'
    if (row[k] == '\\' && k + 1 < row.size()) {
      cell += row[k];
      cell += row[++k];
    } else if (row[k] == '|') {
      cells.push_back(cell);
      cell.clear();
    } else {
      cell += row[k];
    }
  }
  return cells;
}

// Every table of REPORT.md: each row (a line starting with '|') has its header's number of
// cells, and the line under the header is the delimiter row; no line break inside a cell left
// a stray line. Returns the number of tables.
int CheckTables(const std::string& report) {
  const std::vector<std::string> lines = TextLines(report);
  int tables = 0;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    if (lines[k].empty() || lines[k][0] != '|') continue;
    ++tables;
    const std::size_t columns = RowCells(lines[k]).size();
    INFO("table at line " << k + 1 << ": " << lines[k]);
    REQUIRE(k + 1 < lines.size());
    CHECK(RowCells(lines[k + 1]) == std::vector<std::string>(columns, "---"));
    for (k += 2; k < lines.size() && !lines[k].empty(); ++k) {
      INFO("row " << lines[k]);
      CHECK(lines[k][0] == '|');
      CHECK(RowCells(lines[k]).size() == columns);
    }
  }
  return tables;
}

}  // namespace

TEST_CASE("issue 25: a '|' or a line break in any claim text keeps REPORT.md's tables and headings whole", "[report]") {
  const TemporaryDirectory folder("report_escapes");
  // TOML "\n" and "\r\n" escapes: line breaks in the title, a group (a heading), a claim, the
  // paper's text, a unit (inside every number of the row) and a reason; '|' in all of them.
  const std::string claims =
      "[[report.claim]]\ngroup = \"Ranges\\nand | bars\"\nclaim = \"ends | at\\n0.2\"\npaper = 0.2\n"
      "paper_text = \"a | b\\r\\nc\"\nunit = \"r|ad\"\nmodel = \"aid#/x/to\"\nagree_within = 1e-12\n"
      "[[report.claim]]\ngroup = \"Ranges\\nand | bars\"\nclaim = \"made to differ\"\npaper = 2.0\nunit = \"m|s\\n2\"\n"
      "model = \"aid#/x/to\"\nagree_within = 0.1\nwhy = \"because\\nthe | test\"\n"
      "[[report.claim]]\ngroup = \"Plain\"\nclaim = \"back\\\\|slash\"\npaper = 0.2\nunit = \"m\\\\|m\"\n"
      "model = \"aid#/x/to\"\nagree_within = 1e-12\n"
      "[[report.claim]]\ngroup = \"Plain\"\nclaim = \"the preload grows\"\npaper = 4.0\nunit = \"1\"\n"
      "model = \"aid#/y/to\"\nversus = \"aid#/y/from\"\nas = \"change\"\nagree_within_percent = 1\n";
  std::string study = Study(1000.0, claims);
  const std::string title = "title = \"Test report\"";
  study.replace(study.find(title), title.size(), "title = \"Test\\nreport | one\"");
  std::ofstream(folder.path() / "paper.toml") << study;
  const CommandResult run = RunClutchopt("run paper.toml --out out --no-progress", folder.path());
  REQUIRE(run.exit_code == 0);
  const std::string report = ReadTextFile(folder.path() / "out" / "REPORT.md");
  INFO(report);
  CHECK(CheckTables(report) == 3);  // two groups and "Where the numbers come from"
  CHECK(report.find('\r') == std::string::npos);
  const std::vector<std::string> lines = TextLines(report);
  const auto has_line = [&](const std::string& line) { return std::find(lines.begin(), lines.end(), line) != lines.end(); };
  CHECK(has_line("# Test report | one"));
  CHECK(has_line("## Ranges and | bars"));  // one heading for the group, on one line
  CHECK(has_line("## Plain"));
  // The text survives, each '|' escaped in the cells, each line break a space.
  CHECK(has_line("| ends \\| at 0.2 | 0.2 r\\|ad (\"a \\| b c\") | 0.2 r\\|ad | ±1e-12 r\\|ad | agrees |"));
  CHECK(has_line("| made to differ | 2 m\\|s 2 | 0.2 m\\|s 2 | ±0.1 m\\|s 2 | **differs** (1) |"));
  CHECK(has_line("1. made to differ: because the | test"));
  CHECK(has_line("| ends \\| at 0.2 | `aid#/x/to` |  |"));
  // A backslash of the text before a bar: both escaped, so the bar stays in the cell.
  CHECK(has_line("| back\\\\\\|slash | 0.2 m\\\\\\|m | 0.2 m\\\\\\|m | ±1e-12 m\\\\\\|m | agrees |"));
  // The calibrated column's label: a table heading, a section heading and bold text.
  std::ofstream(folder.path() / "calibration.json") << CalibrationSummary(0.05, 0.09);
  std::string calibrated = kCalibratedKey;
  calibrated.replace(calibrated.find("calibrated motor"), 16, "cal | motor\\nB");
  std::ofstream(folder.path() / "paper.toml") << CalibratedStudy(calibrated);
  const CommandResult second = RunClutchopt("run paper.toml --out calibrated --no-progress", folder.path());
  REQUIRE(second.exit_code == 0);
  const std::string calibrated_report = ReadTextFile(folder.path() / "calibrated" / "REPORT.md");
  INFO(calibrated_report);
  CHECK(CheckTables(calibrated_report) == 3);
  const std::vector<std::string> calibrated_lines = TextLines(calibrated_report);
  const auto has = [&](const std::string& line) {
    return std::find(calibrated_lines.begin(), calibrated_lines.end(), line) != calibrated_lines.end();
  };
  CHECK(has("| claim | paper | model | tolerance | verdict | cal \\| motor B | verdict |"));
  CHECK(has("## What the cal | motor B explains"));
  CHECK(calibrated_report.find("**With the cal | motor B: 3 agree, 1 differ.**") != std::string::npos);
}

}  // namespace studies_report_section_test
