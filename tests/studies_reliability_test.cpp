// Issue 14 through the `clutchopt` executable: clutchopt only replaces what it created,
// bounds the work of absurd inputs up front, refuses garbage instead of reporting it as
// success, and keeps its command-line contract (exit 2 and one message for bad input).
// Every refusal is checked for the exact exit code, the message, and that nothing in the
// scratch folder was written or deleted.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {

struct Run {
  int exit_code;  ///< WEXITSTATUS; -1 when the process did not exit normally (a crash)
  std::string out;
  std::string err;
};

std::string Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void WriteText(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

// A scratch folder unique to this test: root/work is the working folder of the CLI, the
// captured output goes beside it so that it does not count as something written.
struct Scratch {
  fs::path root;
  fs::path work;
  Scratch() {
    std::string pattern = (fs::temp_directory_path() / "clutchopt_reliability_XXXXXX").string();
    REQUIRE(::mkdtemp(pattern.data()) != nullptr);
    root = pattern;
    work = root / "work";
    fs::create_directories(work);
  }
  ~Scratch() {
    std::error_code ignored;
    fs::remove_all(root, ignored);
  }
  Run Cli(const std::string& arguments) const {
    const std::string command = "cd '" + work.string() + "' && '" CLUTCHOPT_EXECUTABLE "' " + arguments + " > '" +
                                (root / "stdout.txt").string() + "' 2> '" + (root / "stderr.txt").string() + "'";
    const int status = std::system(command.c_str());
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return {code, Slurp(root / "stdout.txt"), Slurp(root / "stderr.txt")};
  }
  // Every file and folder under work/ with its content ("<dir>" for folders).
  std::map<std::string, std::string> Snapshot() const {
    std::map<std::string, std::string> files;
    for (const auto& entry : fs::recursive_directory_iterator(work))
      files[fs::relative(entry.path(), work).string()] = entry.is_directory() ? "<dir>" : Slurp(entry.path());
    return files;
  }
};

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
  WriteText(s.work / "notes.txt", "my notes\n");
  const auto before = s.Snapshot();
  const Run run = s.Cli(kSurface + " --out notes.txt");
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Catch::Contains("'notes.txt'") && Catch::Contains("exists and is a file"));
  CHECK(s.Snapshot() == before);
}

TEST_CASE("a folder holding the input is refused before the fit", "[reliability][data-loss]") {
  Scratch s;
  WriteText(s.work / "d" / "measurement.csv", MeasurementCsv());
  const auto before = s.Snapshot();
  const Run run = s.Cli("fit d/measurement.csv --out d");
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Catch::Contains("'d'") && Catch::Contains("not written by clutchopt"));
  CHECK(s.Snapshot() == before);
}

TEST_CASE("an unmarked folder with content is refused", "[reliability][data-loss]") {
  Scratch s;
  WriteText(s.work / "mine" / "thesis.tex", "\\documentclass{article}\n");
  const auto before = s.Snapshot();
  const Run run = s.Cli(kSurface + " --out mine");
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Catch::Contains("no .clutchopt-output"));
  CHECK(s.Snapshot() == before);
}

TEST_CASE("an empty folder is accepted and comes back marked", "[reliability][data-loss]") {
  Scratch s;
  fs::create_directories(s.work / "empty");
  const Run run = s.Cli(kSurface + " --out empty");
  REQUIRE(run.exit_code == 0);
  CHECK(fs::is_regular_file(s.work / "empty" / "surface.csv"));
  const auto marker = nlohmann::json::parse(Slurp(s.work / "empty" / kMarker));
  CHECK(marker["tool"] == "clutchopt");
  CHECK(marker["written_by"] == "clutchopt surface");
  CHECK(marker["version"].is_string());
}

TEST_CASE("a clutchopt folder is replaced but not when it holds the input", "[reliability][data-loss]") {
  Scratch s;
  REQUIRE(s.Cli(kSurface + " --out maps").exit_code == 0);
  WriteText(s.work / "maps" / "left_over.txt", "from an older version\n");
  REQUIRE(s.Cli(kSurface + " --out maps").exit_code == 0);
  CHECK_FALSE(fs::exists(s.work / "maps" / "left_over.txt"));  // the whole folder was replaced
  CHECK(fs::is_regular_file(s.work / "maps" / kMarker));

  WriteText(s.work / "maps" / "measurement.csv", MeasurementCsv());
  const auto before = s.Snapshot();
  const Run run = s.Cli("fit maps/measurement.csv --out maps");
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Catch::Contains("holds the input"));
  CHECK(s.Snapshot() == before);
}

TEST_CASE("study names that are not plain folder names are refused", "[reliability][data-loss]") {
  for (const std::string name : {"", "../victim", ".", "..", "a/b", "/tmp/victim", ".hidden"}) {
    INFO("name = '" << name << "'");
    Scratch s;
    WriteText(s.work / "victim" / "precious.txt", "keep me\n");
    WriteText(s.work / "results" / "other" / "precious.txt", "keep me too\n");
    WriteText(s.work / "study.toml", SurfaceStudy("name = \"" + name + "\""));
    const auto before = s.Snapshot();
    const Run run = s.Cli("run study.toml");
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.err, Catch::Contains("study.toml:1: name: '" + name + "'") && Catch::Contains("plain folder name"));
    CHECK(s.Snapshot() == before);
  }
}

TEST_CASE("stale staging folders are removed only when dead and marked", "[reliability][data-loss]") {
  Scratch s;
  const std::string dead = std::to_string(DeadPid());
  const std::string alive = std::to_string(::getpid());
  WriteText(s.work / (".maps.partial-" + dead) / kMarker, "{}\n");
  WriteText(s.work / (".maps.partial-" + dead) / "surface.csv", "half\n");
  WriteText(s.work / (".maps.old-" + dead) / "not_ours.txt", "no marker: not clutchopt's\n");
  WriteText(s.work / (".maps.partial-" + alive) / kMarker, "{}\n");
  WriteText(s.work / (".other.partial-" + dead) / kMarker, "{}\n");
  REQUIRE(s.Cli(kSurface + " --out maps").exit_code == 0);
  CHECK_FALSE(fs::exists(s.work / (".maps.partial-" + dead)));
  CHECK(fs::exists(s.work / (".maps.old-" + dead) / "not_ours.txt"));
  CHECK(fs::exists(s.work / (".maps.partial-" + alive) / kMarker));
  CHECK(fs::exists(s.work / (".other.partial-" + dead) / kMarker));  // another target's: left alone
  CHECK(fs::is_regular_file(s.work / "maps" / "surface.csv"));
}

TEST_CASE("an output folder below a file fails before the work with a clear message", "[reliability][contract]") {
  Scratch s;
  WriteText(s.work / "notes.txt", "my notes\n");
  const auto before = s.Snapshot();
  const Run run = s.Cli(kSurface + " --out notes.txt/maps");
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Catch::Contains("cannot create its parent folder 'notes.txt'"));
  CHECK_THAT(run.err, !Catch::Contains("filesystem error"));
  CHECK(s.Snapshot() == before);
}

