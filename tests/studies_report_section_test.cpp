// The [[report]] section through the executable: claims read from the summaries of earlier
// sections (expected values are the numbers the test writes into the study file, not what
// the code computes), verdicts, a changed study changing the report, every link resolving,
// and bad specs refused with exit 2, one message and nothing written.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/clutchopt_cli.hpp"
#include "tests/temporary_directory.hpp"

namespace studies_report_section_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

namespace fs = std::filesystem;
using clutchopt::testing::CommandResult;
using clutchopt::testing::ReadTextFile;
using clutchopt::testing::RunClutchopt;
using clutchopt::testing::TemporaryDirectory;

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
      {claim + "model = \"aid#/x/to\"\nas = \"sum\"\nagree_within = 0.1\n", "report[1].claim[1].as: 'sum'; allowed: value, ratio, change"},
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
    const CommandResult run = RunClutchopt("run paper.toml --out out", folder.path());
    INFO(c.claims << "\n" << run.stderr_text);
    CHECK(run.exit_code == 2);
    CHECK(run.stderr_text.find(c.message) != std::string::npos);
    CHECK_FALSE(fs::exists(folder.path() / "out"));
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

}  // namespace studies_report_section_test
