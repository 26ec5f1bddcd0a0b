// Issue 14 through the `clutchopt` executable: clutchopt only replaces what it created,
// bounds the work of absurd inputs up front, refuses garbage instead of reporting it as
// success, and keeps its command-line contract (exit 2 and one message for bad input).
// Every refusal is checked for the exact exit code, the message, and that nothing in the
// scratch folder was written or deleted.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/cli_scratch.hpp"
#include "tests/support/held_cli_run.hpp"
#include "tests/support/small_studies.hpp"

namespace studies_reliability_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

namespace fs = std::filesystem;
using namespace clutchopt::testing;  // CliScratch, CliRun, SlurpFile, WriteTextFile

namespace {

// A scratch folder unique to this test (tests/support/cli_scratch.hpp): root/work is the
// working folder of the CLI, the captured output goes beside it.
struct Scratch : CliScratch {
  Scratch() : CliScratch("reliability") {}
};

// Runs each command line (ARGUMENTS, then a text its message holds): each exits 2 saying so.
void CheckEachRefused(const Scratch& s, const std::vector<std::array<std::string, 2>>& arguments_and_message) {
  for (const auto& [arguments, message] : arguments_and_message) {
    INFO(arguments);
    const CliRun run = s.Cli(arguments);
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.err, Catch::Contains(message));
  }
}

// A small surface: 3 x 3 cells, a fraction of a second.
const std::string kSurface = "surface --x lever_angle_rad=0:0.2:3 --y spring.preload=1000:3000:3";

// A force-travel CSV the fit command accepts (a smooth rising curve, 21 points).
std::string MeasurementCsv() {
  std::string csv = "travel_mm,force_N\n";
  for (int k = 0; k <= 20; ++k) {
    const double x = 0.2 * k;
    csv += std::to_string(x) + "," + std::to_string(400.0 * x - 20.0 * x * x) + "\n";
  }
  return csv;
}

// A study with one small surface section; `name_line` is line 1.
std::string SurfaceStudy(const std::string& name_line, const std::string& x_points = "3", const std::string& y_points = "3") {
  return name_line + "\n"
         "[[surface]]\n"
         "name = \"map\"\n"
         "x = { variable = \"lever_angle_rad\", from = 0.0, to = 0.2, points = " + x_points + " }\n"
         "y = { variable = \"spring.preload\", from = 1000.0, to = 3000.0, points = " + y_points + " }\n";
}

pid_t DeadPid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

const char* kMarker = ".clutchopt-output";

}  // namespace

// ---------------------------------------------------------------- 1. data loss

TEST_CASE("an existing file given as the output folder is refused and kept", "[reliability][data-loss]") {
  Scratch s;
  WriteTextFile(s.work / "notes.txt", "my notes\n");
  s.CheckRefused(kSurface + " --out notes.txt", Catch::Contains("'notes.txt'") && Catch::Contains("exists and is a file"));
}

TEST_CASE("the current folder and its parent are refused as output folders", "[reliability][data-loss]") {
  Scratch s;
  WriteTextFile(s.work / "notes.txt", "my notes\n");
  const auto before = s.Snapshot();
  for (const char* out : {".", "..", "./", "/"}) {
    INFO("--out " << out);
    const CliRun run = s.Cli(kSurface + " --out " + out);
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.err, Catch::Contains("output folder '"));
  }
  CHECK(s.Snapshot() == before);
  CHECK(fs::exists(s.root / "work"));
}

TEST_CASE("a folder holding the input is refused before the fit", "[reliability][data-loss]") {
  Scratch s;
  WriteTextFile(s.work / "d" / "measurement.csv", MeasurementCsv());
  s.CheckRefused("fit d/measurement.csv --out d", Catch::Contains("'d'") && Catch::Contains("not written by clutchopt"));
}

TEST_CASE("an unmarked folder with content is refused", "[reliability][data-loss]") {
  Scratch s;
  WriteTextFile(s.work / "mine" / "thesis.tex", "\\documentclass{article}\n");
  s.CheckRefused(kSurface + " --out mine", Catch::Contains("no .clutchopt-output"));
}

TEST_CASE("an empty folder is accepted and comes back marked", "[reliability][data-loss]") {
  Scratch s;
  fs::create_directories(s.work / "empty");
  const CliRun run = s.Cli(kSurface + " --out empty");
  REQUIRE(run.exit_code == 0);
  CHECK(fs::is_regular_file(s.work / "empty" / "surface.csv"));
  const auto marker = nlohmann::json::parse(SlurpFile(s.work / "empty" / kMarker));
  CHECK(marker["tool"] == "clutchopt");
  CHECK(marker["written_by"] == "clutchopt surface");
  CHECK(marker["version"].is_string());
}

TEST_CASE("a clutchopt folder is replaced but not when it holds the input", "[reliability][data-loss]") {
  Scratch s;
  REQUIRE(s.Cli(kSurface + " --out maps").exit_code == 0);
  WriteTextFile(s.work / "maps" / "surface.csv", "edited by hand\n");  // a file clutchopt wrote: replaced
  fs::remove(s.work / "maps" / "surface.svg");                          // or deleted: nothing lost
  REQUIRE(s.Cli(kSurface + " --out maps").exit_code == 0);
  CHECK(SlurpFile(s.work / "maps" / "surface.csv").starts_with("lever_angle_rad"));
  CHECK(fs::is_regular_file(s.work / "maps" / "surface.svg"));
  CHECK(fs::is_regular_file(s.work / "maps" / kMarker));

  WriteTextFile(s.work / "maps" / "measurement.csv", MeasurementCsv());
  s.CheckRefused("fit maps/measurement.csv --out maps", Catch::Contains("holds the input"));
}

TEST_CASE("an output folder inside another clutchopt output folder is refused before any work", "[reliability][data-loss]") {
  // The review of 7c05932: `simulate step --out results/sim1/nested` beside the result
  // results/sim1 was deleted, with a user's file in it, when results/sim1 was written again.
  Scratch s;
  REQUIRE(s.Cli(kSurface + " --out results/sim1").exit_code == 0);
  fs::create_directories(s.work / "results/sim1/plain");
  fs::create_directory_symlink("results/sim1", s.work / "lnk");
  const std::string rule = ", an output folder of clutchopt (it carries .clutchopt-output), which clutchopt replaces as a "
                           "whole when the command that wrote it runs again, deleting this one with it; nothing was "
                           "changed; allowed: an output folder outside every folder clutchopt wrote: choose another "
                           "output folder\n";
  struct Case {
    std::string command, out, outer;
  };
  for (const Case& c : std::vector<Case>{
           {kSurface, "results/sim1/nested", "results/sim1"},
           {kSurface, "results/sim1/a/b/c", "results/sim1"},  // no parent created either
           {kSurface, "results/sim1/plain", "results/sim1"},  // an existing folder inside
           {kSurface, "./results//sim1/nested/", "results/sim1"},
           {"simulate step", "results/sim1/nested", "results/sim1"},
           {"fit d.csv", "results/sim1/fit", "results/sim1"},
           {kSurface, "lnk/nested", "lnk"},  // through a link into it
       }) {
    INFO(c.command << " --out " << c.out);
    WriteTextFile(s.work / "d.csv", MeasurementCsv());
    std::string shown = c.out;
    if (shown.ends_with("/")) shown.pop_back();
    s.CheckRefused(c.command + " --out " + c.out,
                   "clutchopt: error: output folder '" + shown + "': lies inside '" + c.outer + "'" + rule);
  }
  // A study's folder: refused before any work too (no case database beside it).
  WriteTextFile(s.work / "study.toml", SurfaceStudy("name = \"inner\""));
  s.CheckRefused("run study.toml --out results/sim1/inner",
                 "clutchopt: error: output folder 'results/sim1/inner': lies inside 'results/sim1'" + rule);
  // From inside the outer folder: named absolute.
  const auto before = s.Snapshot();
  const std::string command = "cd '" + (s.work / "results/sim1").string() + "' && '" CLUTCHOPT_EXECUTABLE "' " + kSurface +
                              " --out nested 2> '" + (s.root / "inside.err").string() + "' > /dev/null";
  const int status = std::system(command.c_str());
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 2);
  CHECK(SlurpFile(s.root / "inside.err") == "clutchopt: error: output folder 'nested': lies inside '" +
                                                (s.work / "results/sim1").string() + "'" + rule);
  CHECK(s.Snapshot() == before);
  // Beside it, and in a folder whose name only starts like it, is fine.
  CHECK(s.Cli(kSurface + " --out results/sim2").exit_code == 0);
  CHECK(s.Cli(kSurface + " --out results/sim1x/nested").exit_code == 0);
}

TEST_CASE("a clutchopt folder holding another run's output folder or case database is not replaced", "[reliability][data-loss]") {
  // An output nested before the rule above (or moved there), with a file of the user's in it:
  // replacing the outer folder deleted both.
  Scratch s;
  REQUIRE(s.Cli(kSurface + " --out results/sim1").exit_code == 0);
  REQUIRE(s.Cli(kSurface + " --out elsewhere/nested").exit_code == 0);
  fs::create_directories(s.work / "results/sim1/sub");
  fs::rename(s.work / "elsewhere/nested", s.work / "results/sim1/sub/nested");
  WriteTextFile(s.work / "results/sim1/sub/nested/user.txt", "mine\n");
  const std::string allowed = ", which replacing the folder would delete; nothing was changed; allowed: a folder that "
                              "holds only what the run that wrote it wrote: move ";
  s.CheckRefused(kSurface + " --out results/sim1",
                 "clutchopt: error: output folder 'results/sim1': holds 'results/sim1/sub/nested', the output folder of "
                 "another clutchopt run (it carries its own .clutchopt-output)" + allowed +
                     "'results/sim1/sub/nested' out of it, or choose another output folder\n");
  // An interrupted study's case database inside it: its recorded cases.
  fs::rename(s.work / "results/sim1/sub/nested", s.work / "moved_out");
  WriteTextFile(s.work / "results/sim1/.inner.cases/clutchopt-work-folder.txt", "clutchopt's work folder\n");
  WriteTextFile(s.work / "results/sim1/.inner.cases/cases.sqlite", std::string(4096, 'x'));
  s.CheckRefused(kSurface + " --out results/sim1",
                 "clutchopt: error: output folder 'results/sim1': holds 'results/sim1/.inner.cases', the case database "
                 "of an interrupted clutchopt run (it holds clutchopt-work-folder.txt)" + allowed +
                     "'results/sim1/.inner.cases' out of it, or choose another output folder\n");
  // Without them, a plain folder added inside is not clutchopt's either (its marker lists
  // what it wrote): refused until it is moved out.
  fs::remove_all(s.work / "results/sim1/.inner.cases");
  WriteTextFile(s.work / "results/sim1/sub/notes.txt", "added\n");
  s.CheckRefused(kSurface + " --out results/sim1", Catch::Contains("holds the folder 'results/sim1/sub', which clutchopt did not write"));
  fs::remove_all(s.work / "results/sim1/sub");
  REQUIRE(s.Cli(kSurface + " --out results/sim1").exit_code == 0);
  CHECK(SlurpFile(s.work / "moved_out/user.txt") == "mine\n");
}

namespace {

// What the marker of `folder` must list: every entry below it (relative, '/', folders with a
// trailing '/', sorted), the marker left out, walked here independently of clutchopt.
std::vector<std::string> EntriesOnDisk(const fs::path& folder) {
  std::vector<std::string> entries;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    const std::string relative = entry.path().lexically_relative(folder).generic_string();
    if (relative != kMarker) entries.push_back(relative + (entry.is_directory() && !entry.is_symlink() ? "/" : ""));
  }
  std::sort(entries.begin(), entries.end());
  return entries;
}

std::vector<std::string> MarkerEntries(const fs::path& folder) {
  const auto marker = nlohmann::json::parse(SlurpFile(folder / kMarker));
  REQUIRE(marker.contains("entries"));
  return marker["entries"].get<std::vector<std::string>>();
}

// "output folder 'TARGET': holds [the folder ]'ENTRY', which clutchopt did not write ..." for
// one entry.
std::string NotWrittenRefusal(const std::string& target, const std::string& entry, bool folder = false) {
  return "clutchopt: error: output folder '" + target + "': holds " + (folder ? "the folder '" : "'") + entry +
         "', which clutchopt did not write (its .clutchopt-output does not list it); replacing the folder would delete "
         "it; nothing was changed; allowed: a folder that holds only what clutchopt wrote into it: move '" + entry +
         "' out of the folder or delete it, then run again\n";
}

}  // namespace

TEST_CASE("every command lists in its marker exactly what it wrote, the same on a re-run", "[reliability][data-loss]") {
  Scratch s;
  WriteTextFile(s.work / "d.csv", MeasurementCsv());
  WriteTextFile(s.work / "study.toml", SurfaceStudy("name = \"ok\""));
  const std::vector<std::array<std::string, 2>> commands = {
      {kSurface + " --out maps", "maps"},
      {"fit d.csv --out fitted", "fitted"},
      {"simulate step --out sim", "sim"},
      {"run study.toml --no-progress", "results/ok"},
      {"run study.toml --no-progress --no-html --out plain", "plain"},
  };
  for (const auto& [command, folder] : commands) {
    INFO(command);
    REQUIRE(s.Cli(command).exit_code == 0);
    const std::string marker = SlurpFile(s.work / folder / kMarker);
    CHECK(MarkerEntries(s.work / folder) == EntriesOnDisk(s.work / folder));
    CHECK(MarkerEntries(s.work / folder).size() > 1);
    REQUIRE(s.Cli(command).exit_code == 0);  // it holds only what it wrote: replaced
    CHECK(SlurpFile(s.work / folder / kMarker) == marker);  // no time or process id in it
  }
  // `clutchopt page` adds the page it writes to the list.
  CHECK_FALSE(fs::exists(s.work / "plain/index.html"));
  REQUIRE(s.Cli("page plain").exit_code == 0);
  CHECK(MarkerEntries(s.work / "plain") == EntriesOnDisk(s.work / "plain"));
  CHECK(s.Cli("run study.toml --no-progress --no-html --out plain").exit_code == 0);
}

TEST_CASE("a file or folder put into a result by hand is not deleted: the run is refused", "[reliability][data-loss]") {
  // The review of 27069c5: a *.sqlite placed inside a result was deleted with it.
  Scratch s;
  WriteTextFile(s.work / "study.toml", SurfaceStudy("name = \"ok\""));
  REQUIRE(s.Cli("run study.toml --no-progress").exit_code == 0);
  const std::string marker = SlurpFile(s.work / "results/ok" / kMarker);
  // A file at the top, a folder with files, a database at depth in a folder clutchopt wrote.
  WriteTextFile(s.work / "results/ok/notes.txt", "my notes\n");
  s.CheckRefused("run study.toml --no-progress", NotWrittenRefusal("results/ok", "results/ok/notes.txt"));
  fs::rename(s.work / "results/ok/notes.txt", s.work / "notes.txt");
  WriteTextFile(s.work / "results/ok/mine/a.txt", "a\n");
  WriteTextFile(s.work / "results/ok/mine/b/c.txt", "c\n");
  s.CheckRefused("run study.toml --no-progress", NotWrittenRefusal("results/ok", "results/ok/mine", true));
  fs::rename(s.work / "results/ok/mine", s.work / "mine");
  WriteTextFile(s.work / "results/ok/map/analysis.sqlite", "SQLite format 3" + std::string(100, '\0'));
  s.CheckRefused("run study.toml --no-progress", NotWrittenRefusal("results/ok", "results/ok/map/analysis.sqlite"));
  // Several: the first in sorted order is named, and how many more.
  WriteTextFile(s.work / "results/ok/map/a.txt", "a\n");
  WriteTextFile(s.work / "results/ok/z.txt", "z\n");
  s.CheckRefused("run study.toml --no-progress",
                 Catch::StartsWith("clutchopt: error: output folder 'results/ok': holds 'results/ok/map/a.txt', which "
                                   "clutchopt did not write (its .clutchopt-output does not list it), and 2 more entries "
                                   "clutchopt did not write; replacing the folder would delete them;"));
  // Also the single-run commands, and no case database is left beside it by the refusal.
  REQUIRE(s.Cli(kSurface + " --out maps").exit_code == 0);
  WriteTextFile(s.work / "maps/my.sqlite", "SQLite format 3");
  s.CheckRefused(kSurface + " --out maps", NotWrittenRefusal("maps", "maps/my.sqlite"));
  // Moved out: a clean re-run replaces the folder again, with the same marker.
  for (const char* entry : {"map/analysis.sqlite", "map/a.txt", "z.txt"}) fs::remove(s.work / "results/ok" / entry);
  REQUIRE(s.Cli("run study.toml --no-progress").exit_code == 0);
  CHECK(SlurpFile(s.work / "results/ok" / kMarker) == marker);
  CHECK(SlurpFile(s.work / "notes.txt") == "my notes\n");
  CHECK(SlurpFile(s.work / "mine/b/c.txt") == "c\n");
}

TEST_CASE("a file put into the result while a study runs is kept: the swap is refused and --resume continues", "[reliability][data-loss]") {
  Scratch s;
  WriteTextFile(s.work / "study.toml", kSixteenCaseDoeStudy);
  REQUIRE(s.Cli("run study.toml --no-progress").exit_code == 0);
  const std::string marker = SlurpFile(s.work / "results/sizing" / kMarker);
  const std::string database = SlurpFile(s.work / "results/sizing/cases.sqlite");
  HeldRun run(s, "run study.toml --jobs 1 --no-progress");  // held in its products, its cases recorded
  WriteTextFile(s.work / "results/sizing/quasi_static/late.sqlite", "SQLite format 3");
  CHECK(run.Finish() == 2);
  CHECK_THAT(SlurpFile(s.root / "held.err"),
             Catch::Contains("output folder 'results/sizing': holds 'results/sizing/quasi_static/late.sqlite', which "
                             "clutchopt did not write"));
  CHECK(SlurpFile(s.work / "results/sizing/quasi_static/late.sqlite") == "SQLite format 3");
  CHECK(SlurpFile(s.work / "results/sizing/cases.sqlite") == database);  // the previous result as it was
  CHECK(fs::is_regular_file(s.work / "results/.sizing.cases/cases.sqlite"));  // the cases kept for --resume
  fs::rename(s.work / "results/sizing/quasi_static/late.sqlite", s.work / "late.sqlite");
  const CliRun resumed = s.Cli("run study.toml --resume --no-progress");
  CHECK(resumed.exit_code == 0);
  CHECK_FALSE(fs::exists(s.work / "results/.sizing.cases"));
  CHECK(SlurpFile(s.work / "results/sizing" / kMarker) == marker);
}

TEST_CASE("a result whose marker has no list, written by an older clutchopt, is replaced as a whole", "[reliability][data-loss]") {
  Scratch s;
  REQUIRE(s.Cli(kSurface + " --out maps").exit_code == 0);
  WriteTextFile(s.work / "maps" / kMarker, "{\n  \"tool\": \"clutchopt\",\n  \"version\": \"0.1.0\",\n  \"written_by\": "
                                          "\"clutchopt surface\"\n}\n");
  WriteTextFile(s.work / "maps/left_over.txt", "from an older version\n");
  REQUIRE(s.Cli(kSurface + " --out maps").exit_code == 0);
  CHECK_FALSE(fs::exists(s.work / "maps/left_over.txt"));
  CHECK(MarkerEntries(s.work / "maps") == EntriesOnDisk(s.work / "maps"));
}

TEST_CASE("study names that are not plain folder names are refused", "[reliability][data-loss]") {
  for (const std::string name : {"", "../victim", ".", "..", "a/b", "/tmp/victim", ".hidden"}) {
    INFO("name = '" << name << "'");
    Scratch s;
    WriteTextFile(s.work / "victim" / "precious.txt", "keep me\n");
    WriteTextFile(s.work / "results" / "other" / "precious.txt", "keep me too\n");
    WriteTextFile(s.work / "study.toml", SurfaceStudy("name = \"" + name + "\""));
    s.CheckRefused("run study.toml", Catch::Contains("study.toml:1: name: '" + name + "'") && Catch::Contains("plain folder name"));
  }
}

TEST_CASE("a study whose output folder holds the study file is refused", "[reliability][data-loss]") {
  Scratch s;
  // A clutchopt-marked folder is replaceable, but not while it holds the study being run.
  REQUIRE(s.Cli(kSurface + " --out maps").exit_code == 0);
  WriteTextFile(s.work / "maps" / "study.toml", SurfaceStudy("name = \"maps\""));
  s.CheckRefused("run maps/study.toml --out maps", Catch::Contains("holds the input"));
}

TEST_CASE("section names that are not plain folder names are refused", "[reliability][data-loss]") {
  for (const std::string name : {"", "..", "a/b", ".hidden"}) {
    INFO("section name = '" << name << "'");
    Scratch s;
    std::string study = SurfaceStudy("name = \"ok\"");
    study.replace(study.find("name = \"map\""), std::string("name = \"map\"").size(), "name = \"" + name + "\"");
    WriteTextFile(s.work / "study.toml", study);
    s.CheckRefused("run study.toml", Catch::Contains("study.toml:3: surface[1].name") && Catch::Contains("plain folder name"));
  }
}

TEST_CASE("section and study names with DEL, C1, bidirectional or invisible characters are refused", "[reliability][data-loss]") {
  const std::string allowed = "; allowed: a plain folder name (one path component, not starting with '.', no '/' or '\\', "
                              "UTF-8 without control, bidirectional or invisible format characters, 1 to 200 bytes, not "
                              "summary.json, REPORT.md, index.html or cases.sqlite*)\n";
  const std::string reordered = ", which shows the text around it reordered";
  // TOML escapes in the study file; the message shows the bytes.
  const std::vector<std::array<std::string, 2>> names = {
      {"a\\u007Fb", "'a\\x7Fb' contains a control character"},
      {"a\\u0085b", "'a\\xC2\\x85b' contains a control character"},
      {"abc\\u202Etxt", "'abc\\xE2\\x80\\xAEtxt' contains the bidirectional control character U+202E" + reordered},
      {"a\\u2067b", "'a\\xE2\\x81\\xA7b' contains the bidirectional control character U+2067" + reordered},
      {"a\\u200Bb", "'a\\xE2\\x80\\x8Bb' contains the invisible character U+200B"},
  };
  for (const auto& [name, why] : names) {
    INFO(name);
    Scratch s;
    std::string study = SurfaceStudy("name = \"ok\"");
    study.replace(study.find("name = \"map\""), std::string("name = \"map\"").size(), "name = \"" + name + "\"");
    WriteTextFile(s.work / "study.toml", study);
    s.CheckRefused("run study.toml --no-progress", "clutchopt: error: study.toml:3: surface[1].name: " + why + allowed);
    WriteTextFile(s.work / "study.toml", SurfaceStudy("name = \"" + name + "\""));
    s.CheckRefused("run study.toml --no-progress", "clutchopt: error: study.toml:1: name: " + why + allowed);
  }
}

TEST_CASE("stale staging folders are removed only when dead and marked", "[reliability][data-loss]") {
  Scratch s;
  const std::string dead = std::to_string(DeadPid());
  const std::string alive = std::to_string(::getpid());
  WriteTextFile(s.work / (".maps.partial-" + dead) / kMarker, "{}\n");
  WriteTextFile(s.work / (".maps.partial-" + dead) / "surface.csv", "half\n");
  WriteTextFile(s.work / (".maps.old-" + dead) / "not_ours.txt", "no marker: not clutchopt's\n");
  WriteTextFile(s.work / (".maps.partial-" + alive) / kMarker, "{}\n");
  WriteTextFile(s.work / (".other.partial-" + dead) / kMarker, "{}\n");
  REQUIRE(s.Cli(kSurface + " --out maps").exit_code == 0);
  CHECK_FALSE(fs::exists(s.work / (".maps.partial-" + dead)));
  CHECK(fs::exists(s.work / (".maps.old-" + dead) / "not_ours.txt"));
  CHECK(fs::exists(s.work / (".maps.partial-" + alive) / kMarker));
  CHECK(fs::exists(s.work / (".other.partial-" + dead) / kMarker));  // another target's: left alone
  CHECK(fs::is_regular_file(s.work / "maps" / "surface.csv"));
}

TEST_CASE("an output folder below a file fails before the work with a clear message", "[reliability][contract]") {
  Scratch s;
  WriteTextFile(s.work / "notes.txt", "my notes\n");
  const auto before = s.Snapshot();
  const CliRun run = s.Cli(kSurface + " --out notes.txt/maps");
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Catch::Contains("cannot create its parent folder 'notes.txt'"));
  CHECK_THAT(run.err, !Catch::Contains("filesystem error"));
  CHECK(s.Snapshot() == before);
}

// ---------------------------------------------------------------- 2. crash, unbounded work

TEST_CASE("deeply nested TOML is refused before parsing", "[reliability][crash]") {
  Scratch s;
  std::string header = "[";
  for (int k = 0; k < 100000; ++k) header += "a.";
  WriteTextFile(s.work / "header.toml", header + "a]\nx = 1\n");
  WriteTextFile(s.work / "arrays.toml", "x = " + std::string(100000, '[') + std::string(100000, ']') + "\n");
  std::string inline_tables = "x = ";
  for (int k = 0; k < 20000; ++k) inline_tables += "{a=";
  WriteTextFile(s.work / "inline.toml", inline_tables + "1" + std::string(20000, '}') + "\n");
  std::string dotted = "spring";
  for (int k = 0; k < 100000; ++k) dotted += ".a";
  WriteTextFile(s.work / "dotted.toml", "# comment [[[[ \"\n" + dotted + " = 1\n");
  const auto before = s.Snapshot();
  for (const char* file : {"header.toml", "arrays.toml", "inline.toml", "dotted.toml"}) {
    INFO(file);
    const CliRun run = s.Cli(std::string("params --params ") + file);
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.err, Catch::Contains(std::string(file) + ":") && Catch::Contains("nesting deeper than 64"));
  }
  CHECK(s.Snapshot() == before);
}

TEST_CASE("shallow TOML with brackets in strings and many numbers still parses", "[reliability][crash]") {
  Scratch s;
  std::string numbers = "# [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[\n"
                        "parameter_set = \"paper\" # {{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{\n"
                        "[spring]\npreload = 1.5e3\n";
  WriteTextFile(s.work / "ok.toml", numbers);
  const CliRun run = s.Cli("params --params ok.toml --json");
  REQUIRE(run.exit_code == 0);
  CHECK(nlohmann::json::parse(run.out)["fields"]["spring.preload"]["value"].get<double>() == 1500.0);
}

TEST_CASE("non-regular and oversized parameter files are refused", "[reliability][garbage]") {
  Scratch s;
  fs::create_directories(s.work / "folder.toml");
  WriteTextFile(s.work / "big.toml", std::string(2 << 20, '#'));
  const auto before = s.Snapshot();
  CheckEachRefused(s, {{"params --params /dev/zero", "/dev/zero: not a regular file"},
                       {"params --params folder.toml", "folder.toml: not a regular file (a folder)"},
                       {"params --params big.toml", "big.toml: 2097152 bytes; allowed at most 1048576 bytes"},
                       {"run folder.toml", "not a regular file"}});
  CHECK(s.Snapshot() == before);
}

TEST_CASE("absurd sizes in a study are refused up front naming the field", "[reliability][crash]") {
  Scratch s;
  WriteTextFile(s.work / "cells.toml", SurfaceStudy("name = \"cells\"", "10000", "10000"));
  WriteTextFile(s.work / "samples.toml", "name = \"samples\"\n[[simulation]]\nname = \"long\"\nduration_s = 1e4\n"
                                     "sample_interval_s = 1e-3\n");
  WriteTextFile(s.work / "finer.toml", "name = \"finer\"\n[[simulation]]\nname = \"long\"\nsample_interval_s = 1e-4\n"
                                   "duration_s = 1e4\n");
  WriteTextFile(s.work / "steps.toml", "name = \"steps\"\n[[simulation]]\nname = \"fine\"\nduration_s = 1e3\n"
                                   "sample_interval_s = 1e-2\nintegrator = \"rk4\"\nstep_s = 1e-8\n");
  WriteTextFile(s.work / "upshift.toml", "name = \"upshift\"\n[[upshift]]\nname = \"fine\"\ntime_step_s = 1e-7\n"
                                     "post_shift_time_s = 10\n");
  WriteTextFile(s.work / "pid.toml", "name = \"pid\"\n[[optimize]]\nname = \"gains\"\nproblem = \"pid_gains\"\n"
                                 "rk4_step_s = 1e-12\n"
                                 "[[optimize.variable]]\nparameter = \"controller.position_gain\"\nlower = 1\nupper = 20\n"
                                 "[[optimize.scenario]]\nkind = \"step\"\n");
  WriteTextFile(s.work / "wrap.toml", SurfaceStudy("name = \"wrap\"", "4294967298"));
  const auto before = s.Snapshot();
  const std::map<std::string, std::string> expected = {
      {"cells.toml", "surface[1].y.points: x.points x y.points = 10000 x 10000 = 100000000 cells; allowed at most 250000"},
      // At the key's line (it was the section's), and the one limit a study meets (1e8 samples
      // read "more than 1e7 samples", the integrators' bound, before).
      {"samples.toml", "samples.toml:5: simulation[1].sample_interval_s: duration_s / sample_interval_s = 10000 / 0.001 = "
                       "10000000 samples; allowed at most 200000 (raise sample_interval_s or shorten duration_s)\n"},
      {"finer.toml", "finer.toml:4: simulation[1].sample_interval_s: duration_s / sample_interval_s = 10000 / 0.0001 = "
                     "100000000 samples; allowed at most 200000"},
      {"steps.toml", "steps.toml:7: simulation[1].step_s: duration_s / step_s = 1000 / 1e-08 = 100000000000 RK4 steps; "
                     "allowed at most 50000000"},
      {"upshift.toml", "upshift[1].time_step_s: run time / time_step_s"},
      {"pid.toml", "pid.toml:5: optimize[1].rk4_step_s: duration_s / rk4_step_s"},
      {"wrap.toml", "wrap.toml:4: surface[1].x.points: 4294967298 is out of range; allowed [2, 100000]"},
  };
  for (const auto& [file, message] : expected) {
    INFO(file);
    const CliRun run = s.Cli("run " + file);
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.err, Catch::Contains(message));
    CHECK_THAT(run.err, !Catch::Contains("bad_alloc"));
  }
  CHECK(s.Snapshot() == before);
}

TEST_CASE("a setting outside the range of its field list exits 2 naming file, line, field and range, and writes nothing", "[reliability][fields]") {
  Scratch s;
  const std::string doe = "[[doe]]\nname = \"x\"\nmethod = \"sobol\"\n";
  const std::string factor = "factors = [ { parameter = \"spring.preload\", from = 1000.0, to = 3000.0 } ]\noutputs = [\"aiding_force_N\"]\n";
  const std::string fit = "[[fit]]\nname = \"x\"\ndata = \"" + std::string(CLUTCHOPT_SOURCE_DIR) + "/data/clamp_force.csv\"\n"
                          "force_column = \"normal_force_kN\"\n";
  // file, text, the whole message (each ends the line).
  const std::vector<std::array<std::string, 3>> cases = {
      {"doe1.toml", "name = \"d\"\n" + doe + "samples = 0\n" + factor, "doe1.toml:5: doe[1].samples: 0 is out of range; allowed [1, 1000000]"},
      {"doe2.toml", "name = \"d\"\n" + doe + "samples = 8\nmain_effect_bins = 101\n" + factor,
       "doe2.toml:6: doe[1].main_effect_bins: 101 is out of range; allowed [2, 100]"},
      {"doe3.toml", "name = \"d\"\n[[doe]]\nname = \"x\"\nmethod = \"full-factorial\"\n"
                    "factors = [ { parameter = \"spring.preload\", from = 1000.0, to = 3000.0, levels = 1001 } ]\noutputs = [\"aiding_force_N\"]\n",
       "doe3.toml:5: doe[1].factors[1].levels: 1001 is out of range; allowed [2, 1000]"},
      {"surface1.toml", SurfaceStudy("name = \"s\"", "1"), "surface1.toml:4: surface[1].x.points: 1 is out of range; allowed [2, 100000]"},
      {"surface2.toml", SurfaceStudy("name = \"s\"", "3", "100001"),
       "surface2.toml:5: surface[1].y.points: 100001 is out of range; allowed [2, 100000]"},
      {"sim1.toml", "name = \"sim\"\n[[simulation]]\nname = \"x\"\ncontroller = { current_gain = 2e4 }\n",
       "sim1.toml:4: simulation[1].controller.current_gain: 20000 is out of range; allowed [1e-09, 10000] V/A"},
      {"sim2.toml", "name = \"sim\"\n[[simulation]]\nname = \"x\"\nend_stops = { damping = -1.0 }\n",
       "sim2.toml:4: simulation[1].end_stops.damping: -1 is out of range; allowed [0, 1000] N*m*s/rad"},
      {"up1.toml", "name = \"up\"\n[[upshift]]\nname = \"x\"\nshift_engine_speed = 800\n",
       "up1.toml:4: upshift[1].shift_engine_speed: 800 is out of range; allowed [1, 700] rad/s"},
      {"fit1.toml", "name = \"f\"\n" + fit + "degree = 0\n", "fit1.toml:6: fit[1].degree: 0 is out of range; allowed [1, 10]"},
      {"fit2.toml", "name = \"f\"\n" + fit + "model = \"almen-laszlo\"\npoissons_ratio = 0\n",
       "fit2.toml:7: fit[1].poissons_ratio: 0 is out of range; allowed (0, 0.5)"},
      // A model group of [[upshift]]: the model's own field list.
      {"up2.toml", "name = \"up\"\n[[upshift]]\nname = \"x\"\nengine = { throttle = 1.5 }\n",
       "up2.toml:4: upshift[1].engine.throttle: 1.5 is out of range; allowed [0, 1]"},
      // Values given for a parameter: its own range, in the key's unit.
      {"doe4.toml", "name = \"d\"\n" + doe + "samples = 8\nfactors = [ { parameter = \"lever.slider_arm_mm\", from = 100.0, to = 1200.0 } ]\n"
                    "outputs = [\"aiding_force_N\"]\n",
       "doe4.toml:6: doe[1].factors[1].to: 1200 mm is out of range; allowed [0.1, 1000] mm"},
      {"surface3.toml", "name = \"s\"\n[[surface]]\nname = \"x\"\nx = { variable = \"lever_angle_rad\", from = 0.0, to = 0.3, points = 3 }\n"
                        "y = { variable = \"spring.preload\", from = -1.0, to = 1000.0 }\n",
       "surface3.toml:5: surface[1].y.from: -1 N is out of range; allowed [0, 100000] N"},
      {"qs1.toml", "name = \"q\"\n[[quasi_static]]\nname = \"x\"\nat = { motor_angle_rad = 10.0 }\nset = { \"spring.preload\" = 200000.0 }\n",
       "qs1.toml:5: quasi_static[1].set.spring.preload: 200000 N is out of range; allowed [0, 100000] N"},
      {"sens1.toml", "name = \"s\"\n[[sensitivity]]\nname = \"x\"\nmethod = \"sobol\"\nsamples = 4\n"
                     "factors = [ { parameter = \"spring.preload\", plus_minus_percent = 0 } ]\noutputs = [\"aiding_force_N\"]\n",
       "sens1.toml:6: sensitivity[1].factors[1].plus_minus_percent: 0 is out of range; allowed (0, 100] %"},
      {"sens2.toml", "name = \"s\"\n[[sensitivity]]\nname = \"x\"\nmethod = \"sobol\"\nsamples = 4\nseed = -1\n"
                     "factors = [ { parameter = \"spring.preload\", from = 1000.0, to = 3000.0 } ]\noutputs = [\"aiding_force_N\"]\n",
       "sens2.toml:6: sensitivity[1].seed: -1 is out of range; allowed [0, 9223372036854775807]"},
      // Single-field ranges moved to field lists.
      {"mc1.toml", "name = \"m\"\n[[montecarlo]]\nname = \"x\"\nsamples = 1\ntolerances = [ { parameter = \"spring.preload\", sd = 50.0 } ]\n"
                   "outputs = [\"aiding_force_N\"]\n",
       "mc1.toml:4: montecarlo[1].samples: 1 is out of range; allowed [2, 1000000]"},
      {"robust1.toml", "name = \"r\"\n[[robust]]\nname = \"x\"\nfailure_probability = 0\n",
       "robust1.toml:4: robust[1].failure_probability: 0 is out of range; allowed [1e-12, 0.5]"},
      {"opt1.toml", "name = \"o\"\n[[optimize]]\nname = \"x\"\ntravel_points = 2\n",
       "opt1.toml:4: optimize[1].travel_points: 2 is out of range; allowed [3, 2001]"},
  };
  for (const auto& [file, text, message] : cases) WriteTextFile(s.work / file, text);
  const auto before = s.Snapshot();
  for (const auto& [file, text, message] : cases) {
    INFO(file);
    const CliRun run = s.Cli("run " + file + " --out out");
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.err, Catch::Contains("clutchopt: error: " + message + "\n"));
  }
  CHECK(s.Snapshot() == before);
}

TEST_CASE("absurd sizes on the command line are refused up front", "[reliability][crash]") {
  Scratch s;
  const auto before = s.Snapshot();
  CheckEachRefused(s, {{"surface --x lever_angle_rad=0:0.2:10000 --y spring.preload=1000:3000:10000 --out big",
                        "100000000 cells; allowed at most 250000"},
                       {"surface --x lever_angle_rad=0:0.2:4294967298 --y spring.preload=1000:3000:3 --out big",
                        "--x lever_angle_rad=0:0.2:4294967298: POINTS 4294967298: allowed [2, 100000]"},
                       {"simulate disturbance --integrator rk4 --step 1e-8 --out sim",
                        "step_s: duration_s / step_s = 10 / 1e-08 = 1000000000 RK4 steps; allowed at most"}});
  CHECK(s.Snapshot() == before);
}

TEST_CASE("a flag that sets a field is refused with the range of the study file's key", "[reliability][fields]") {
  Scratch s;
  const auto before = s.Snapshot();
  // flag, the whole message; the study-file key with the same range is refused in the test above.
  const std::vector<std::array<std::string, 2>> cases = {
      {"upshift --shift-set engine.throttle=1.5 --out up", "--shift-set engine.throttle=1.5: allowed [0, 1]"},
      {"upshift --shift-set upshift.shift_engine_speed=800 --out up", "--shift-set upshift.shift_engine_speed=800: allowed [1, 700] rad/s"},
      {"upshift --step 0.001 --out up", "--step 0.001: allowed [1e-07, 0.0001] s"},
      {"surface --x lever_angle_rad=0:0.3:3 --y spring.preload=-1:1000:3 --out map",
       "--y spring.preload=-1:1000:3: FROM -1: allowed [0, 100000] N"},
  };
  for (const auto& [arguments, message] : cases) {
    INFO(arguments);
    const CliRun run = s.Cli(arguments);
    CHECK(run.exit_code == 2);
    CHECK(run.err == "clutchopt: error: " + message + "\n");
  }
  CHECK(s.Snapshot() == before);
}

// ---------------------------------------------------------------- 3. success on garbage

TEST_CASE("a diverging RK4 run fails and writes nothing", "[reliability][garbage]") {
  Scratch s;
  s.CheckRefused("simulate step --integrator rk4 --set motor.coil_inductance=1e-12 --out sim",
                 Catch::Contains("variant 'with spring'") && Catch::Contains("not finite from t = ") &&
                     Catch::Contains("reduce the RK4 step") && Catch::Contains("cvode"));
}

TEST_CASE("set assignments take plain decimal numbers only", "[reliability][garbage]") {
  Scratch s;
  for (const std::string value : {"0x10", "0x1p4", "inf", "nan", "1e400", "7e4x", "1,5", ""}) {
    INFO("value '" << value << "'");
    const CliRun run = s.Cli("params --set 'spring.stiffness=" + value + "'");
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.err, Catch::Contains("--set spring.stiffness: '" + value + "' is not a finite number in plain decimal notation"));
  }
  const CliRun good = s.Cli("params --json --set spring.stiffness=+7.5e4");
  REQUIRE(good.exit_code == 0);
  CHECK(nlohmann::json::parse(good.out)["fields"]["spring.stiffness"]["value"].get<double>() == 75000.0);
  const CliRun at = s.Cli("quasi-static --at motor_angle_rad=0x24");
  CHECK(at.exit_code == 2);
}

TEST_CASE("a parameter set twice in one source is refused naming both places", "[reliability][garbage]") {
  Scratch s;
  WriteTextFile(s.work / "twice.toml", "[lever]\npiston_arm = 0.05\npiston_arm_mm = 50\n");
  const CliRun file = s.Cli("params --params twice.toml");
  CHECK(file.exit_code == 2);
  CHECK_THAT(file.err, Catch::Contains("twice.toml:3: lever.piston_arm_mm: sets lever.piston_arm again") &&
                           Catch::Contains("first set at twice.toml:2 as lever.piston_arm"));
  const CliRun command_line = s.Cli("params --set spring.preload=1000 --set spring.preload=2000");
  CHECK(command_line.exit_code == 2);
  CHECK_THAT(command_line.err, Catch::Contains("spring.preload: sets spring.preload again"));
  // A later source overrides an earlier one: file, then --set.
  WriteTextFile(s.work / "once.toml", "[spring]\npreload = 1000\n");
  const CliRun override_run = s.Cli("params --json --params once.toml --set spring.preload=2000");
  REQUIRE(override_run.exit_code == 0);
  CHECK(nlohmann::json::parse(override_run.out)["fields"]["spring.preload"]["value"].get<double>() == 2000.0);
}

// ---------------------------------------------------------------- 4. contract

TEST_CASE("command-line errors exit 2 with one message and help exits 0", "[reliability][contract]") {
  Scratch s;
  const auto before = s.Snapshot();
  for (const std::string arguments : {"--no-such-option", "params --no-such-option", "no-such-command", "",
                                      "surface --x lever_angle_rad=0:1:3", "optimize study.toml --starts 0",
                                      "fit --degree x data.csv"}) {
    INFO("clutchopt " << arguments);
    const CliRun run = s.Cli(arguments);
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.err, Catch::StartsWith("clutchopt: error: "));
    CHECK(std::count(run.err.begin(), run.err.end(), '\n') == 1);
  }
  CHECK(s.Snapshot() == before);
  const CliRun help = s.Cli("--help");
  CHECK(help.exit_code == 0);
  CHECK_THAT(help.out, Catch::Contains("Subcommands"));
  CHECK(s.Cli("surface --help").exit_code == 0);
}

TEST_CASE("more than 1024 --jobs are refused before any work", "[reliability][crash]") {
  // `--jobs 100000` on a 60 000-case DOE aborted (SIGABRT) after two minutes and 2.3 GB.
  Scratch s;
  WriteTextFile(s.work / "study.toml", SurfaceStudy("name = \"jobs\""));
  const CliRun run = s.CheckRefused(
      "run study.toml --jobs 100000 --out out",
      "clutchopt: error: --jobs: '100000' is out of range; expected an integer from 0 to 1024 (0: all cores) "
      "(see clutchopt --help)\n");
  CHECK(s.Cli("run study.toml --jobs 1024 --out out").exit_code == 0);
}

TEST_CASE("an empty --out or --params is refused instead of falling back to a default", "[reliability][contract]") {
  // `--out ''` (e.g. an unset shell variable) used to write results/fit_data and exit 0;
  // `--params ''` used the default parameters without a word.
  Scratch s;
  WriteTextFile(s.work / "data.csv", MeasurementCsv());
  WriteTextFile(s.work / "study.toml", SurfaceStudy("name = \"empty_out\""));
  const auto before = s.Snapshot();
  for (const std::string& arguments : std::vector<std::string>
       {"fit data.csv --out ''", "run study.toml --out ''", "optimize study.toml --out ''", "simulate step --out ''",
        "upshift --out ''", kSurface + " --out ''", "params --params ''", "simulate step --params '' --out sim"}) {
    INFO("clutchopt " << arguments);
    const CliRun run = s.Cli(arguments);
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.err, Catch::StartsWith("clutchopt: error: ") && Catch::Contains("an empty path"));
    CHECK(std::count(run.err.begin(), run.err.end(), '\n') == 1);
  }
  CHECK(s.Snapshot() == before);
}

TEST_CASE("a duplicate design variable in a later section fails before the first section runs", "[reliability][contract]") {
  Scratch s;
  WriteTextFile(s.work / "study.toml",
            SurfaceStudy("name = \"both\"") +
                "[[optimize]]\nname = \"sizing\"\n[optimize.objective]\nquantity = \"motor_torque_engaging_Nm\"\n"
                "[[optimize.variable]]\nparameter = \"spring.preload\"\nlower = 1000\nupper = 5000\n"
                "[[optimize.variable]]\nparameter = \"spring.preload\"\nlower = 1000\nupper = 4000\n");
  const auto before = s.Snapshot();
  const CliRun run = s.Cli("run study.toml");
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Catch::Contains("study.toml:15: optimize[1].variable[2].parameter: 'spring.preload' is already "
                                      "variable[1] (line 11)"));
  CHECK_THAT(run.err, !Catch::Contains("[1/2]"));  // no section started
  CHECK(s.Snapshot() == before);
}

TEST_CASE("a UTF-8 byte-order mark in a TOML file is accepted", "[reliability][contract]") {
  Scratch s;
  WriteTextFile(s.work / "bom.toml", "\xEF\xBB\xBF[spring]\npreload = 1234\n");
  const CliRun run = s.Cli("params --json --params bom.toml");
  REQUIRE(run.exit_code == 0);
  CHECK(nlohmann::json::parse(run.out)["fields"]["spring.preload"]["value"].get<double>() == 1234.0);
  WriteTextFile(s.work / "bom_study.toml", "\xEF\xBB\xBF" + SurfaceStudy("name = \"bom\""));
  const CliRun study = s.Cli("run bom_study.toml --out bom");
  CHECK(study.exit_code == 0);
  CHECK(fs::is_regular_file(s.work / "bom" / "map" / "surface.csv"));
}

}  // namespace studies_reliability_test
