// The study runner checks every section before the first one runs: a bad later section
// fails at once with its file:line: field message, no section's progress line is printed
// (none ran) and no output folder exists. In process (RunStudy, stderr captured) and
// through the `clutchopt` executable (exit code 2).
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "studies/io/input_error.hpp"
#include "studies/study_runner.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/temporary_directory.hpp"
#include "tests/support/text_file.hpp"

namespace studies_study_runner_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;
using clutchopt::testing::TemporaryDirectory;
namespace fs = std::filesystem;
using clutchopt::testing::ReadTextFile;

namespace {

std::string DataFile(const std::string& name) { return std::string(CLUTCHOPT_SOURCE_DIR) + "/data/" + name; }

// Outcome of RunStudy with stderr redirected into a file.
struct InProcessRun {
  bool threw_input_error = false;
  std::string message;  ///< the InputError's text
  std::string err;      ///< everything written to stderr (progress lines)
};

InProcessRun RunStudyCapturingStderr(const StudyOptions& options, const fs::path& folder) {
  const fs::path err_file = folder / "stderr.txt";
  std::fflush(stderr);
  const int saved = ::dup(2);
  const int file = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  REQUIRE(saved >= 0);
  REQUIRE(file >= 0);
  ::dup2(file, 2);
  ::close(file);
  InProcessRun run;
  try {
    RunStudy(options);
  } catch (const InputError& error) {
    run.threw_input_error = true;
    run.message = error.what();
  } catch (...) {
    std::fflush(stderr);
    ::dup2(saved, 2);
    ::close(saved);
    throw;
  }
  std::fflush(stderr);
  ::dup2(saved, 2);
  ::close(saved);
  run.err = ReadTextFile(err_file);
  return run;
}

// A small valid section of each kind (fast to run; they must never run in these tests).
const std::string kSurface =
    "x = { variable = \"lever_angle_rad\", from = 0, to = 0.3, points = 5 }\n"
    "y = { variable = \"spring.preload\", from = 0, to = 10, points = 3 }\n";

struct BadStudy {
  std::string description;
  std::string text;      ///< the study file
  std::string location;  ///< "study.toml:LINE: FIELD" the message must contain
  std::string reason;    ///< what is wrong, as the section's reader says it
};

std::vector<BadStudy> BadStudies() {
  const std::string upward = DataFile("diaphragm_upward.csv");
  return {
      {"surface then a surface with a non-integer axis size",
       "name = \"s\"\n[[surface]]\nname = \"a\"\n" + kSurface +        // lines 2-5
           "[[surface]]\nname = \"b\"\n"                                // lines 6-7
           "x = { variable = \"lever_angle_rad\", from = 0, to = 0.3, points = \"many\" }\n"  // line 8
           "y = { variable = \"spring.preload\", from = 0, to = 10, points = 3 }\n",
       "study.toml:8: surface[2].x.points", "expected an integer"},
      {"simulation (a 2 s CVODE run) then an upshift with an out-of-range time step",
       "name = \"s\"\n"
       "[[simulation]]\nname = \"sim\"\nsteps = [ { time_s = 0.1, value = 36.0 } ]\n"  // lines 2-4
       "[[upshift]]\nname = \"shift\"\ntime_step_s = 1.0\n",                             // lines 5-7
       "study.toml:7: upshift[1].time_step_s", "1 is out of range; allowed [1e-07, 0.0001] s"},
      {"fit then a fit whose data file does not exist",
       "name = \"s\"\n"
       "[[fit]]\nname = \"good\"\ndata = \"" + upward + "\"\ndirection_column = \"direction\"\n"  // lines 2-5
       "[[fit]]\nname = \"bad\"\ndata = \"no_such_file.csv\"\n",                               // lines 6-8
       "study.toml:8: fit[2].data", "no_such_file.csv: cannot open the file"},
      {"fit then a fit naming a column the data file lacks",
       "name = \"s\"\n"
       "[[fit]]\nname = \"good\"\ndata = \"" + upward + "\"\ndirection_column = \"direction\"\n"  // lines 2-5
       "[[fit]]\nname = \"bad\"\ndata = \"" + upward + "\"\nforce_column = \"load_N\"\n",       // lines 6-9
       "study.toml:8: fit[2].data", "load_N"},
      {"fit then an optimize section with an unknown key",
       "name = \"s\"\n"
       "[[fit]]\nname = \"good\"\ndata = \"" + upward + "\"\n"  // lines 2-4
       "[[optimize]]\nname = \"opt\"\ntravel_pints = 41\n",      // lines 5-7
       "study.toml:7: optimize[1].travel_pints", "unknown key"},
      {"simulation then a simulation with an unknown integrator",
       "name = \"s\"\n"
       "[[simulation]]\nname = \"one\"\n"                      // lines 2-3
       "[[simulation]]\nname = \"two\"\nintegrator = \"euler\"\n",  // lines 4-6
       "study.toml:6: simulation[2].integrator", "expected cvode or rk4"},
  };
}

}  // namespace

TEST_CASE("study runner: a bad later section fails before any section runs - nothing written") {
  for (const auto& study : BadStudies()) {
    SECTION(study.description) {
      const TemporaryDirectory scratch("study_runner_bad");
      const fs::path& folder = scratch.path();
      const fs::path study_file = folder / "study.toml";
      std::ofstream(study_file) << study.text;
      StudyOptions options;
      options.study_file = "study.toml";
      options.out = (folder / "out").string();
      const fs::path previous = fs::current_path();
      fs::current_path(folder);  // messages name the study file as given
      const InProcessRun run = RunStudyCapturingStderr(options, folder);
      fs::current_path(previous);
      INFO(run.message);
      INFO(run.err);
      CHECK(run.threw_input_error);
      CHECK_THAT(run.message, Catch::Contains(study.location) && Catch::Contains(study.reason));
      // No section started: the runner prints "[k/n] kind name ..." before each one.
      CHECK(run.err.find("[1/") == std::string::npos);
      CHECK(run.err.find("done") == std::string::npos);
      CHECK_FALSE(fs::exists(folder / "out"));
      for (const auto& entry : fs::directory_iterator(folder))
        CHECK(entry.path().filename().string().find("out") == std::string::npos);
    }
  }
}

TEST_CASE("study runner: a valid study still runs every section after the checks - in file order") {
  const TemporaryDirectory scratch("study_runner_good");
  const fs::path& folder = scratch.path();
  std::ofstream(folder / "study.toml") << "name = \"s\"\n[[surface]]\nname = \"a\"\n" + kSurface +
                                              "[[fit]]\nname = \"f\"\ndata = \"" + DataFile("diaphragm_upward.csv") +
                                              "\"\ndirection_column = \"direction\"\n";
  StudyOptions options;
  options.study_file = (folder / "study.toml").string();
  options.out = (folder / "out").string();
  const InProcessRun run = RunStudyCapturingStderr(options, folder);
  INFO(run.message);
  REQUIRE_FALSE(run.threw_input_error);
  CHECK_THAT(run.err, Catch::Contains("[1/2] surface a ...") && Catch::Contains("[2/2] fit f ..."));
  CHECK(fs::exists(folder / "out" / "summary.json"));
  CHECK(fs::exists(folder / "out" / "a" / "surface.csv"));
  CHECK(fs::exists(folder / "out" / "f" / "summary.json"));
}

// The executable: CLUTCHOPT_EXECUTABLE when the build defines it (as for tests/studies/cli/commands_test.cpp),
// else the one built beside this test (build/studies/clutchopt next to build/tests/).
fs::path Executable() {
#ifdef CLUTCHOPT_EXECUTABLE
  return CLUTCHOPT_EXECUTABLE;
#else
  return fs::read_symlink("/proc/self/exe").parent_path().parent_path() / "studies" / "clutchopt";
#endif
}

TEST_CASE("study runner: `clutchopt run` exits with 2 and the section's message before running anything") {
  const fs::path executable = Executable();
  INFO("executable: " << executable.string());
  REQUIRE(fs::exists(executable));
  const BadStudy study = BadStudies()[1];  // a 2 s closed-loop simulation, then a bad upshift
  const TemporaryDirectory scratch("study_runner_cli");
  const fs::path& folder = scratch.path();
  std::ofstream(folder / "study.toml") << study.text;
  const testing::CommandResult run =
      testing::RunCommand(testing::ShellQuote(executable.string()) + " run study.toml --out out", folder);
  const std::string& err = run.stderr_text;
  INFO(err);
  REQUIRE_FALSE(run.signalled);
  CHECK(run.exit_code == 2);
  CHECK_THAT(err, Catch::Contains("clutchopt: error: " + study.location) && Catch::Contains(study.reason));
  CHECK(err.find("[1/2]") == std::string::npos);
  CHECK(err.find("done") == std::string::npos);
  CHECK_FALSE(fs::exists(folder / "out"));
}

// The checks are no stricter than the runs: every shipped study file passes them (run from
// the source folder, as scripts/quickstart.sh does, so that diaphragm_fit paths resolve).
TEST_CASE("study runner: every shipped study file passes the checks") {
  const fs::path source = CLUTCHOPT_SOURCE_DIR;
  const fs::path previous = fs::current_path();
  fs::current_path(source);
  int studies = 0;
  for (const auto& entry : fs::directory_iterator(source / "studies")) {
    if (entry.path().extension() != ".toml") continue;
    // Parameter files (no sections) live there too; a study has a top-level name.
    const std::string text = ReadTextFile(entry.path());
    if (text.find("\n[[") == std::string::npos) continue;
    StudyOptions options;
    options.study_file = "studies/" + entry.path().filename().string();
    INFO(options.study_file);
    CHECK_NOTHROW(CheckStudy(options));
    ++studies;
  }
  fs::current_path(previous);
  CHECK(studies >= 6);
}

}  // namespace studies_study_runner_test
