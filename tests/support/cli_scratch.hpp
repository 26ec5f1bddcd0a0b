// A scratch folder for tests that run the `clutchopt` executable (CLUTCHOPT_EXECUTABLE) and
// check what it did to the disk: root/work is the command's working folder; its captured
// output and any helper files go into root, beside work, so that they do not count as
// something the command wrote. Snapshot() lists every entry under work with its type, size
// and a hash of its content, so `Snapshot() == before` says nothing was written or deleted.
#pragma once

#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <type_traits>

#include "tests/support/temporary_directory.hpp"
#include "tests/support/text_file.hpp"

namespace clutchopt::testing {

struct CliRun {
  int exit_code;  ///< WEXITSTATUS; -1 when the process did not exit normally (a crash, a signal)
  std::string out;
  std::string err;
};

/// ReadTextFile (tests/support/text_file.hpp) under the name the CLI tests use.
inline std::string SlurpFile(const std::filesystem::path& path) { return ReadTextFile(path); }

/// 64-bit FNV-1a of `text` (a content fingerprint for snapshots, not a security hash).
inline std::uint64_t ContentHash(const std::string& text) {
  std::uint64_t hash = 14695981039346656037ull;
  for (unsigned char c : text) hash = (hash ^ c) * 1099511628211ull;
  return hash;
}

class CliScratch {
 public:
  explicit CliScratch(const std::string& prefix = "cli") : directory_(prefix), root(directory_.path()), work(root / "work") {
    std::filesystem::create_directories(work);
  }

  /// The shell command that runs `clutchopt ARGUMENTS` in work/ with `environment` (e.g.
  /// "PATH=/x:$PATH") before it, output into root/NAME.out and root/NAME.err; `exec`, so
  /// that the shell's process id is clutchopt's.
  std::string Command(const std::string& arguments, const std::string& name, const std::string& environment = "") const {
    return "cd '" + work.string() + "' && " + environment + (environment.empty() ? "" : " ") + "exec '" CLUTCHOPT_EXECUTABLE "' " +
           arguments + " > '" + (root / (name + ".out")).string() + "' 2> '" + (root / (name + ".err")).string() + "'";
  }

  /// Runs `clutchopt ARGUMENTS` in work/ and waits for it.
  CliRun Cli(const std::string& arguments, const std::string& environment = "") const {
    const int status = std::system(Command(arguments, "cli", environment).c_str());
    const CliRun run{WIFEXITED(status) ? WEXITSTATUS(status) : -1, SlurpFile(root / "cli.out"), SlurpFile(root / "cli.err")};
    UNSCOPED_INFO("clutchopt " << arguments << "\nexit code " << run.exit_code << "\nstderr: " << run.err);
    return run;
  }

  /// Runs `clutchopt ARGUMENTS` in work/ with its standard output into `stdout_target`
  /// (e.g. /dev/full) instead of the capture; `out` of the result is empty.
  CliRun CliWithStdout(const std::string& arguments, const std::string& stdout_target) const {
    const std::string command = "cd '" + work.string() + "' && exec '" CLUTCHOPT_EXECUTABLE "' " + arguments + " > '" +
                                stdout_target + "' 2> '" + (root / "cli.err").string() + "'";
    const int status = std::system(command.c_str());
    const CliRun run{WIFEXITED(status) ? WEXITSTATUS(status) : -1, "", SlurpFile(root / "cli.err")};
    UNSCOPED_INFO("clutchopt " << arguments << " > " << stdout_target << "\nexit code " << run.exit_code
                               << "\nstderr: " << run.err);
    return run;
  }

  /// Starts `clutchopt ARGUMENTS` in work/ without waiting; returns its process id (output
  /// into root/NAME.out, root/NAME.err).
  pid_t Start(const std::string& arguments, const std::string& name, const std::string& environment = "") const {
    const std::string command = Command(arguments, name, environment);
    const pid_t child = ::fork();
    if (child == 0) {
      ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    REQUIRE(child > 0);
    return child;
  }

  /// Waits for a process of Start(); its exit code, -1 when a signal ended it.
  static int Wait(pid_t child) {
    int status = 0;
    REQUIRE(::waitpid(child, &status, 0) == child);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  /// Runs `clutchopt ARGUMENTS` and checks that it refused them as bad input: exit code 2,
  /// standard error `expected_err` to the letter, nothing under work/ written or deleted.
  CliRun CheckRefused(const std::string& arguments, const std::string& expected_err) const {
    const auto before = Snapshot();
    const CliRun run = Cli(arguments);
    CHECK(run.exit_code == 2);
    CHECK(run.err == expected_err);
    CHECK(Snapshot() == before);
    return run;
  }

  /// The same with standard error matched by `err_matcher` (e.g. Catch::Contains(...)).
  template <class ErrMatcher>
    requires std::is_base_of_v<Catch::Matchers::Impl::MatcherUntypedBase, ErrMatcher>
  CliRun CheckRefused(const std::string& arguments, const ErrMatcher& err_matcher) const {
    const auto before = Snapshot();
    const CliRun run = Cli(arguments);
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.err, err_matcher);
    CHECK(Snapshot() == before);
    return run;
  }

  /// Every file, folder and symbolic link under work/: "dir", "link -> TARGET", "special"
  /// (a pipe or socket, not read) or "file SIZE HASH", by path relative to work/.
  std::map<std::string, std::string> Snapshot() const {
    namespace fs = std::filesystem;
    std::map<std::string, std::string> entries;
    for (const auto& entry : fs::recursive_directory_iterator(work)) {
      const std::string name = fs::relative(entry.path(), work).string();
      if (entry.is_symlink()) entries[name] = "link -> " + fs::read_symlink(entry.path()).string();
      else if (entry.is_directory()) entries[name] = "dir";
      else if (!entry.is_regular_file()) entries[name] = "special";  // a FIFO: reading it would block
      else {
        const std::string content = SlurpFile(entry.path());
        entries[name] = "file " + std::to_string(content.size()) + " " + std::to_string(ContentHash(content));
      }
    }
    return entries;
  }

 private:
  TemporaryDirectory directory_;

 public:
  const std::filesystem::path root;
  const std::filesystem::path work;
};

/// Waits until `file` holds `text` or process `pid` (of CliScratch::Start) has ended; true
/// when the text came. Polls every 20 ms; a run that ended is reaped.
inline bool WaitForText(const std::filesystem::path& file, const std::string& text, pid_t pid) {
  for (;;) {
    if (SlurpFile(file).find(text) != std::string::npos) return true;
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) return false;
    ::usleep(20000);
  }
}

}  // namespace clutchopt::testing
