// studies/io/emergency_cleanup.hpp with the stop handlers of studies/io/stop_request.hpp, in a
// forked child (a second signal ends the process): the first signal only asks to stop; a
// second one within kRepeatedStopSignalWindow_s, or while a CleanupScope is alive, is ignored;
// one after that ends the process with 128 + the signal, after removing the registered staging
// folder (nested folders, files, a symbolic link not followed), the registered lock file, the
// registered gnuplot process group and the parent folders the run made (while empty), with one
// message naming what was kept.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "studies/io/emergency_cleanup.hpp"
#include "studies/io/status_lines.hpp"
#include "studies/io/stop_request.hpp"
#include "tests/support/temporary_directory.hpp"
#include "tests/support/text_file.hpp"

namespace studies_emergency_cleanup_test {  // each test file in its own namespace: unity batches

namespace fs = std::filesystem;
using namespace clutchopt;
using clutchopt::testing::ReadTextFile;
using clutchopt::testing::TemporaryDirectory;
using clutchopt::testing::WriteTextFile;

namespace {

void Sleep(double seconds) {
  timespec pause{static_cast<time_t>(seconds), static_cast<long>((seconds - static_cast<double>(static_cast<time_t>(seconds))) * 1e9)};
  while (::nanosleep(&pause, &pause) != 0) {
  }
}

// What the forked child does between its signals.
enum class Between { nothing, wait_past_window, wait_past_window_in_cleanup };

// Forks; the child installs the stop handlers, raises SIGTERM, does `between`, raises
// `second` and, when it still runs, ends with exit code 7. Returns the child's wait status;
// its stderr goes to `err`.
int ChildWithTwoSignals(Between between, int second, const fs::path& err, const char* status_line = nullptr) {
  const int err_file = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  REQUIRE(err_file >= 0);
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    const StatusLinesScope on(true);
    StatusLine("\n");  // to the test's stderr: an earlier test may have left a status line open
    ::dup2(err_file, 2);
    if (status_line) StatusLine("%s", status_line);  // left open: the message starts on its own line
    InstallStopHandlers();
    ::raise(SIGTERM);
    if (between != Between::nothing) Sleep(kRepeatedStopSignalWindow_s + 0.2);
    if (between == Between::wait_past_window_in_cleanup) {
      const CleanupScope cleanup;
      ::raise(second);
      ::_exit(StopSignal() == SIGTERM ? 7 : 8);
    }
    ::raise(second);
    ::_exit(StopSignal() == SIGTERM ? 7 : 8);
  }
  ::close(err_file);
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  return status;
}

}  // namespace

TEST_CASE("a repeated stop signal within the window or during a cleanup is the same request", "[stop_request]") {
  TemporaryDirectory dir("emergency");
  for (const Between between : {Between::nothing, Between::wait_past_window_in_cleanup}) {
    CAPTURE(static_cast<int>(between));
    const int status = ChildWithTwoSignals(between, SIGTERM, dir / "err");
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 7);  // went on, the first signal recorded
    CHECK(ReadTextFile(dir / "err").empty());
  }
}

TEST_CASE("a second stop signal later removes the staging folder, the lock file and the plots, then ends the run", "[stop_request]") {
  TemporaryDirectory dir("emergency");
  const fs::path staging = dir / ".out.partial-1", cases = dir / ".out.cases", lock_file = dir / ".out.lock";
  WriteTextFile(staging / ".clutchopt-output", "{}\n");
  WriteTextFile(staging / "section/sub/deep.csv", "a,b\n1,2\n");
  for (int k = 0; k < 300; ++k) WriteTextFile(staging / "many" / ("f" + std::to_string(k) + ".txt"), "x");  // several getdents64 calls
  WriteTextFile(dir / "outside/keep.txt", "kept\n");
  fs::create_directory_symlink(dir / "outside", staging / "link");  // removed, not followed
  // A stand-in plot: a process group of its own that would run for a minute.
  const pid_t plot = ::fork();
  REQUIRE(plot >= 0);
  if (plot == 0) {
    ::setpgid(0, 0);
    ::execlp("sleep", "sleep", "60", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::setpgid(plot, plot);
  for (const bool with_cases : {false, true}) {
    CAPTURE(with_cases);
    if (with_cases) fs::create_directory(cases);
    WriteTextFile(lock_file, "1 clutchopt test\n");
    const int lock = ::open(lock_file.c_str(), O_RDWR | O_CLOEXEC);
    REQUIRE(lock >= 0);
    {
      // Parent folders the run made: removed while empty (made/inner), kept when not (full/).
      fs::create_directories(dir / "made/inner");
      WriteTextFile(dir / "full/inner/other.txt", "another run's\n");
      const EmergencyFolderRemoval removal(
          staging.string(), "while writing 'out'; nothing was replaced; run the command again", cases.string(),
          "while writing 'out'; nothing was replaced; continue with --resume",
          {(dir / "made").string(), (dir / "made/inner").string(), (dir / "full").string(), (dir / "full/inner").string()});
      const EmergencyLockRelease release(lock_file.string(), lock);
      if (!with_cases) RegisterEmergencyProcessGroup(plot);
      const int status = ChildWithTwoSignals(Between::wait_past_window, SIGINT, dir / "err");
      UnregisterEmergencyProcessGroup(plot);
      REQUIRE(WIFEXITED(status));
      CHECK(WEXITSTATUS(status) == 128 + SIGINT);
    }
    CHECK(ReadTextFile(dir / "err") == std::string("clutchopt: stopped at once by a second SIGINT while writing 'out'; nothing was "
                                                   "replaced; ") +
                                           (with_cases ? "continue with --resume\n" : "run the command again\n"));
    CHECK_FALSE(fs::exists(fs::symlink_status(staging)));
    CHECK_FALSE(fs::exists(lock_file));
    CHECK(ReadTextFile(dir / "outside/keep.txt") == "kept\n");
    CHECK_FALSE(fs::exists(dir / "made"));
    CHECK(ReadTextFile(dir / "full/inner/other.txt") == "another run's\n");
    if (!with_cases) {  // the plot's group was killed
      int plot_status = 0;
      REQUIRE(::waitpid(plot, &plot_status, 0) == plot);
      CHECK(WIFSIGNALED(plot_status));
      CHECK(WTERMSIG(plot_status) == SIGKILL);
      WriteTextFile(staging / "section/a.csv", "1\n");  // the next round's staging folder
    }
    ::close(lock);
  }
}

TEST_CASE("a second stop signal without anything registered ends the process with a message", "[stop_request]") {
  TemporaryDirectory dir("emergency");
  const int status = ChildWithTwoSignals(Between::wait_past_window, SIGTERM, dir / "err", "[1/1] simulation long ...");
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 128 + SIGTERM);
  CHECK(ReadTextFile(dir / "err") == "[1/1] simulation long ...\nclutchopt: stopped at once by a second SIGTERM; nothing was left behind\n");
}

}  // namespace studies_emergency_cleanup_test
