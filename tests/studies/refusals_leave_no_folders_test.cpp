// Issue 25 (review of round 3), through the `clutchopt` executable: a refused command leaves
// the disk as it was, also the parent folders of its output folder, and an empty path is
// refused naming its option or key.
//
// `clutchopt fit bad.csv --out deep/a/b` found the bad data after it had created deep/ and
// deep/a for the output folder, and left them behind (and results/ when --out defaulted to
// it). Here every command meets a bad input with --out under a fresh nonexistent deep path,
// and the scratch folder's listing must be the same before and after. An empty path
// (`clutchopt fit ''`, `--set diaphragm_fit=`, `parameters_file = ""`) was opened as "" and
// reported as ": cannot open the file".
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "tests/support/cli_scratch.hpp"
#include "tests/support/small_studies.hpp"

namespace studies_refusals_leave_no_folders_test {  // each test file in its own namespace: unity batches

using clutchopt::testing::CliRun;
using clutchopt::testing::CliScratch;
using clutchopt::testing::WriteTextFile;

namespace {

const std::string kBadCsvMessage = "bad.csv:1: travel column 'travel_mm': no such column; columns are: a, b";

// The files the refused commands read: a CSV without the travel column (found only while the
// fit reads it, after the output folder was prepared) and a study whose [[fit]] reads it.
void WriteInputs(const CliScratch& s) {
  WriteTextFile(s.work / "bad.csv", "a,b\n1,x\n");
  WriteTextFile(s.work / "fit_study.toml", "name = \"s\"\n[[fit]]\nname = \"f\"\ndata = \"bad.csv\"\n");
}

// Each of `refused` (clutchopt's arguments, its one error message): exit 2, exactly that
// message, no internal function name in it, and the scratch folder as `before`.
void CheckEachRefused(const CliScratch& s, const std::vector<std::pair<std::string, std::string>>& refused,
                      const std::map<std::string, std::string>& before) {
  for (const auto& [arguments, message] : refused) {
    INFO("clutchopt " << arguments);
    const CliRun run = s.Cli(arguments);
    CHECK(run.exit_code == 2);
    CHECK(run.err == "clutchopt: error: " + message + "\n");
    CHECK(run.err.find("PistonTravelFor") == std::string::npos);
    CHECK(s.Snapshot() == before);
  }
}

}  // namespace

TEST_CASE("every command refused with --out under a new deep path leaves no folder behind", "[reliability][refusal]") {
  CliScratch s("no-folders");
  WriteInputs(s);
  const auto before = s.Snapshot();
  // command line -> its one message
  const std::vector<std::pair<std::string, std::string>> refused = {
      {"fit bad.csv --out deep/a/b", kBadCsvMessage},
      {"fit bad.csv", kBadCsvMessage},  // --out defaults to results/fit_bad: no results/ is left
      {"simulate step --set spring.preload=-5 --out deep/a/b", "--set: spring.preload: value -5 is out of range; allowed [0, 100000] N"},
      {"upshift --shift-set engine.throttle=7 --out deep/a/b", "--shift-set engine.throttle=7: allowed [0, 1]"},
      {"surface --x normal_force_N=0:1e9:3 --y spring.preload=1000:3000:3 --out deep/a/b",
       "--x normal_force_N=0:1e9:3: normal_force_N = 1000000000: beyond what this diaphragm's normal force reaches within "
       "its valid travel; allowed [0, 4235] N (Fn (16) at diaphragm.valid_travel_max = 10 mm)"},
      {"run fit_study.toml --out deep/a/b", "fit_study.toml:4: fit[1].data: " + kBadCsvMessage},
      {"run fit_study.toml", "fit_study.toml:4: fit[1].data: " + kBadCsvMessage},  // results/s by default
      {"optimize fit_study.toml --out deep/a/b", "fit_study.toml:4: fit[1].data: " + kBadCsvMessage},
      {"page deep/a/b", "deep/a/b: no such folder; allowed: a study output folder of clutchopt"},
      {"page --index deep/a/b", "deep/a/b: no such folder"},
      {"quasi-static --at normal_force_N=1e12",
       "--at normal_force_N = 1000000000000: beyond what this diaphragm's normal force reaches within its valid travel; "
       "allowed [0, 4235] N (Fn (16) at diaphragm.valid_travel_max = 10 mm)"},
      {"params --params deep/a/b.toml", "deep/a/b.toml: cannot open the file (it does not exist)"},
  };
  CheckEachRefused(s, refused, before);
}

TEST_CASE("a refusal keeps parent folders that existed before and removes only those it made", "[reliability][refusal]") {
  CliScratch s("no-folders");
  WriteInputs(s);
  WriteTextFile(s.work / "deep/keep.txt", "mine\n");  // deep/ is the user's: it stays, with its file
  // Nothing under work/ changes: deep/a and deep/a/b removed, deep/ and deep/keep.txt kept.
  s.CheckRefused("fit bad.csv --out deep/a/b/c", "clutchopt: error: " + kBadCsvMessage + "\n");
  // The same command with good data creates them and keeps them.
  WriteTextFile(s.work / "good.csv", "travel_mm,force_N\n1,10\n2,20\n3,31\n4,39\n5,52\n6,60\n7,71\n");
  CHECK(s.Cli("fit good.csv --degree 2 --out deep/a/b/c").exit_code == 0);
  CHECK(std::filesystem::is_regular_file(s.work / "deep/a/b/c/summary.json"));
}

TEST_CASE("an empty path argument, option or key is refused naming it", "[reliability][refusal]") {
  CliScratch s("empty-path");
  WriteInputs(s);
  WriteTextFile(s.work / "empty_fit.toml", "diaphragm_fit = \"\"\n");
  WriteTextFile(s.work / "empty_params_file.toml", "name = \"s\"\nparameters_file = \"\"\n[[fit]]\nname = \"f\"\ndata = \"bad.csv\"\n");
  WriteTextFile(s.work / "empty_data.toml", "name = \"s\"\n[[fit]]\nname = \"f\"\ndata = \"\"\n");
  const auto before = s.Snapshot();
  const std::string allowed = ": an empty path; allowed: a file or folder name";
  const std::vector<std::pair<std::string, std::string>> refused = {
      {"fit ''", "fit DATA" + allowed},
      {"run ''", "STUDY (the study file)" + allowed},
      {"optimize ''", "STUDY (the study file)" + allowed},
      {"page ''", "page FOLDER" + allowed},
      {"page --index ''", "page --index" + allowed},
      {"params --set diaphragm_fit=", "--set diaphragm_fit" + allowed},
      {"params --params empty_fit.toml", "empty_fit.toml:1: diaphragm_fit" + allowed},
      {"run empty_params_file.toml", "empty_params_file.toml:2: parameters_file" + allowed},
      {"run empty_data.toml", "empty_data.toml:4: fit[1].data" + allowed},
      {"params --params ''", "--params" + allowed + " (see clutchopt --help)"},
      {"fit bad.csv --out ''", "--out" + allowed + " (see clutchopt --help)"},
      {"run fit_study.toml --out ''", "--out" + allowed + " (see clutchopt --help)"},
  };
  CheckEachRefused(s, refused, before);
}

TEST_CASE("a path of one space is shown quoted in the message, as every path that is not plain", "[reliability][messages]") {
  // "clutchopt: error:  : cannot open the file": the name ' ' read as nothing before the colon.
  CliScratch s("quoted-paths");
  const auto before = s.Snapshot();
  const std::vector<std::pair<std::string, std::string>> refused = {
      {"params --params ' '", "' ': cannot open the file (it does not exist)"},
      {"params --params 'my params.toml'", "'my params.toml': cannot open the file (it does not exist)"},
      {"run ' '", "' ': cannot open the file (it does not exist)"},
      {"fit ' ' --out out", "' ': cannot open the file (it does not exist)"},
      {"page ' '", "' ': no such folder; allowed: a study output folder of clutchopt"},
  };
  CheckEachRefused(s, refused, before);
}

TEST_CASE("a parameter file whose stated size is 0 but that has content is read, not taken as empty", "[reliability][refusal]") {
  // /proc/self/status: a regular file of st_size 0 whose text is not TOML. It was read as an
  // empty file, "no overrides", exit 0.
  CliScratch s("proc-file");
  const auto before = s.Snapshot();
  const CliRun run = s.Cli("params --params /proc/self/status");
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Catch::StartsWith("clutchopt: error: /proc/self/status:1"));
  CHECK(std::count(run.err.begin(), run.err.end(), '\n') == 1);
  CHECK(run.out.empty());
  CHECK(s.Snapshot() == before);
}

TEST_CASE("clutchopt page shows a folder name that is not UTF-8 escaped", "[reliability][messages]") {
  CliScratch s("page-name");
  WriteTextFile(s.work / "study.toml", clutchopt::testing::kSixteenCaseDoeStudy);
  REQUIRE(s.Cli("run study.toml --jobs 1 --no-progress --no-html").exit_code == 0);
  std::filesystem::rename(s.work / "results/sizing", s.work / "results/caf\xe9");
  const CliRun run = s.Cli("page 'results/caf\xe9'");
  CHECK(run.exit_code == 0);
  CHECK(run.err == "clutchopt: wrote results/caf\\xE9/index.html\n");
  CHECK(std::filesystem::is_regular_file(s.work / "results/caf\xe9/index.html"));
}

TEST_CASE("a force the design cannot reach is refused before any work, naming its option or key", "[reliability][refusal]") {
  // `clutchopt surface` with a normal_force_N axis beyond the diaphragm's reach exited 1 with
  // a message naming no axis, file or line (the inverse of (16) threw mid-surface).
  CliScratch s("reach");
  WriteTextFile(s.work / "surface.toml", "name = \"s\"\n[[surface]]\nname = \"map\"\n"
                "x = { variable = \"normal_force_N\", from = 0.0, to = 1e9, points = 3 }\n"
                "y = { variable = \"spring.preload\", from = 1000.0, to = 3000.0, points = 3 }\n");
  WriteTextFile(s.work / "surface_at.toml", "name = \"s\"\n[[surface]]\nname = \"map\"\nat = { piston_force_N = 1e6 }\n"
                "x = { variable = \"lever.l1_over_l2\", from = 0.1, to = 0.2, points = 3 }\n"
                "y = { variable = \"spring.preload\", from = 1000.0, to = 3000.0, points = 3 }\n");
  WriteTextFile(s.work / "simulation.toml", "name = \"s\"\n[[simulation]]\nname = \"sim\"\nduration_s = 2.0\n"
                "setpoint = \"normal_force_N\"\nsteps = [ { time_s = 1.0, value = 1e9 } ]\n");
  // The shipped sizing study with a target beyond reach (its first section's key, line 23).
  std::string sizing = clutchopt::testing::SlurpFile(std::filesystem::path(CLUTCHOPT_SOURCE_DIR) / "studies/optimize_sizing.toml");
  REQUIRE(sizing.find("target_normal_force_N = 3000.0") != std::string::npos);
  sizing.replace(sizing.find("target_normal_force_N = 3000.0"), std::string("target_normal_force_N = 3000.0").size(),
                 "target_normal_force_N = 1e9");
  WriteTextFile(s.work / "optimize.toml", sizing);
  const auto before = s.Snapshot();
  const std::string normal = ": beyond what this diaphragm's normal force reaches within its valid travel; allowed [0, 4235] N "
                             "(Fn (16) at diaphragm.valid_travel_max = 10 mm)";
  const std::vector<std::pair<std::string, std::string>> refused = {
      {"surface --x normal_force_N=0:1e9:3 --y spring.preload=1000:3000:3 --out m",
       "--x normal_force_N=0:1e9:3: normal_force_N = 1000000000" + normal},
      {"surface --x spring.preload=1000:3000:3 --y normal_force_N=0:1e7:3 --out m",
       "--y normal_force_N=0:1e7:3: normal_force_N = 10000000" + normal},
      // The reach depends on the cell when an axis sweeps the diaphragm: the cell is named.
      {"surface --x spring.preload=1000:3000:3 --y diaphragm.normal_force_stiffness=100:1e6:3 --at normal_force_N=3000 --out m",
       "--at normal_force_N=3000: normal_force_N = 3000 (at diaphragm.normal_force_stiffness = 100): beyond what this "
       "diaphragm's normal force reaches within its valid travel; allowed [0, 0.806666666] N (Fn (16) at "
       "diaphragm.valid_travel_max = 10 mm)"},
      {"quasi-static --at piston_force_N=2000",
       "--at piston_force_N = 2000: beyond what this diaphragm's piston force reaches; allowed [0, 1793.09316] N (the "
       "largest Fc (15) within diaphragm.valid_travel_max = 10 mm)"},
      {"run surface.toml", "surface.toml:4: surface[1].x.to: normal_force_N = 1000000000" + normal},
      {"run surface_at.toml",
       "surface_at.toml:4: surface[1].at: piston_force_N = 1000000: beyond what this diaphragm's piston force reaches; "
       "allowed [0, 1793.09316] N (the largest Fc (15) within diaphragm.valid_travel_max = 10 mm)"},
      {"run simulation.toml", "simulation.toml:6: simulation[1].steps[1].value: normal_force_N = 1000000000 (variant 'run')" + normal},
      {"optimize optimize.toml",
       "optimize.toml:23: optimize[1].target_normal_force_N: 1000000000 N at the start design" + normal},
  };
  CheckEachRefused(s, refused, before);
  // Just inside the reach the surface is drawn (the limit is the one the message states).
  CHECK(s.Cli("surface --x normal_force_N=0:4235:3 --y spring.preload=1000:3000:3 --out m").exit_code == 0);
}

TEST_CASE("a parent folder whose name is not UTF-8 is blamed, not the file in it", "[reliability][messages]") {
  CliScratch s("utf8");
  const std::string latin1 = "caf\xe9";
  WriteTextFile(s.work / latin1 / "data.csv", "travel_mm,force_N\n1,10\n2,20\n3,31\n4,39\n");
  s.CheckRefused("fit '" + latin1 + "/data.csv' --degree 2 --out out",
                 "clutchopt: error: 'caf\\xE9/data.csv': the folder name 'caf\\xE9' is not valid UTF-8 (byte 4 of it); "
                 "summary.json records every input's name as UTF-8 text: rename that folder\n");
  s.CheckRefused("surface --x lever_angle_rad=0:0.2:3 --y spring.preload=1000:3000:3 --out '" + latin1 + "/maps'",
                 "clutchopt: error: output folder 'caf\\xE9/maps': the folder name 'caf\\xE9' is not valid UTF-8 (byte 4 "
                 "of it); summary.json records it as UTF-8 text: choose another name\n");
}

// A study's parameters_file that is missing, a folder or a device is named with the key that
// names it, as diaphragm_fit and design_from are (issue 25 review, D8: only the file was named).
TEST_CASE("a parameters_file that cannot be read is named with the study's line and key", "[reliability][messages]") {
  CliScratch s("params_file");
  const std::string sections = "[[quasi_static]]\nname = \"q\"\nat = { normal_force_N = 3000.0 }\n";
  WriteTextFile(s.work / "missing.toml", "name = \"s\"\nparameters_file = \"absent.toml\"\n" + sections);
  WriteTextFile(s.work / "device.toml", "name = \"s\"\nparameters_file = \"/dev/zero\"\n" + sections);
  WriteTextFile(s.work / "folder.toml", "name = \"s\"\n\nparameters_file = \"sub\"\n" + sections);
  std::filesystem::create_directories(s.work / "sub");
  s.CheckRefused(
      "run missing.toml --out o",
      "clutchopt: error: missing.toml:2: parameters_file: absent.toml: cannot open the file (it does not exist)\n");
  s.CheckRefused("run device.toml --out o",
                 "clutchopt: error: device.toml:2: parameters_file: /dev/zero: not a regular file "
                 "(a device, pipe or socket); allowed: a regular file\n");
  s.CheckRefused("run folder.toml --out o",
                 "clutchopt: error: folder.toml:3: parameters_file: sub: not a regular file (a "
                 "folder); allowed: a regular file\n");
}

// summary.json holds a title and the fitted columns' names as UTF-8 text: such text that is
// not UTF-8 failed after the work, exit 1, with the JSON library's own message (issue 25
// review, D3). The CSV's column is Latin-1 too, so --y names an existing column.
TEST_CASE("a title or column name that is not UTF-8 is refused before any work", "[reliability][messages]") {
  CliScratch s("utf8");
  const std::string latin1 = "caf\xe9";
  WriteTextFile(s.work / "data.csv", "travel_mm," + latin1 + "_N\n1,10\n2,20\n3,31\n4,39\n");
  const std::string not_utf8 = ": not valid UTF-8 (byte 4); allowed: UTF-8 text (see clutchopt --help)\n";
  s.CheckRefused(
      "surface --x lever_angle_rad=0:0.2:3 --y spring.preload=1000:3000:3 --title '" + latin1 + "' --out maps",
      "clutchopt: error: --title" + not_utf8);
  s.CheckRefused("fit data.csv --y travel_mm --x travel_mm --degree 2 --title '" + latin1 + "' --out out",
                 "clutchopt: error: --title" + not_utf8);
  s.CheckRefused("fit data.csv --y '" + latin1 + "_N' --degree 2 --out out", "clutchopt: error: --y" + not_utf8);
  s.CheckRefused("fit data.csv --y force_N --weight '" + latin1 + "' --degree 2 --out out",
                 "clutchopt: error: --weight" + not_utf8);
  // UTF-8 text beyond ASCII is a title like any other.
  CHECK(s.Cli("surface --x lever_angle_rad=0:0.2:3 --y spring.preload=1000:3000:3 --title 'caf\xc3\xa9 \xc2\xb1' --out "
              "maps")
            .exit_code == 0);
}

TEST_CASE("out-of-range --jobs and --max-work values are shown exactly, in one line", "[reliability][messages]") {
  CliScratch s("numbers");
  WriteTextFile(s.work / "doe.toml", clutchopt::testing::kSixteenCaseDoeStudy);
  const auto before = s.Snapshot();
  for (const std::string jobs : {"99999999999999999999", "-99999999999999999999", "1025", "-1"}) {
    INFO("--jobs " << jobs);
    const CliRun run = s.Cli("run doe.toml --jobs " + jobs);
    CHECK(run.exit_code == 2);
    CHECK(run.err == "clutchopt: error: --jobs: '" + jobs + "' is out of range; expected an integer from 0 to 1024 (0: all "
                     "cores) (see clutchopt --help)\n");
  }
  // Beyond int in any other integer option: the same style with the option's own range, not
  // CLI11's "Could not convert" nor int's range.
  const CliRun degree = s.Cli("fit doe.toml --degree 99999999999999999999");
  CHECK(degree.exit_code == 2);
  CHECK(degree.err == "clutchopt: error: --degree 99999999999999999999: allowed [1, 10]\n");  // as --degree 11
  // The limit as given, and a suggestion above both the estimate and the limit.
  const std::string hint = " a section may ask for (docs/reliability.md#bounded-work); nothing was run: reduce the section, "
                           "or raise the limit explicitly, e.g. --max-work 1e+05\n";
  for (const std::string limit : {"1.5", "15999.5", "12345.678"}) {
    INFO("--max-work " << limit);
    const CliRun run = s.Cli("run doe.toml --max-work " + limit);
    CHECK(run.exit_code == 2);
    CHECK(run.err == "clutchopt: error: doe.toml:2: doe[1] ('quasi_static'): the estimated work is 16000 model evaluations "
                     "(16 cases x 1000 each), above the limit of " + limit + hint);
  }
  CHECK(s.Snapshot() == before);
}

}  // namespace studies_refusals_leave_no_folders_test
