// A `clutchopt` run held at a known point without timing: a stand-in `gnuplot` first in
// PATH blocks its first call until the test creates a file, so the run stops in its
// products with its cases committed, its staging folder and (for a study) its case database
// present. The test only waits for that point (a file the stand-in creates), checking on
// every poll that the run has not ended instead.
#pragma once

#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/cli_scratch.hpp"

namespace clutchopt::testing {

// A run held in its first gnuplot call (see the file comment).
class HeldRun {
 public:
  HeldRun(const CliScratch& s, const std::string& arguments) : s_(s) {
    const std::filesystem::path bin = s.root / "bin";
    std::filesystem::create_directories(bin);
    // mkdir is atomic: only the first call blocks; later ones (and other runs) pass at once.
    // It also stops waiting once the scratch folder is gone: a test that ended before the
    // release was seen left it polling for good.
    WriteTextFile(bin / "gnuplot", "#!/bin/sh\nif mkdir '" + (s.root / "held").string() +
                                       "' 2>/dev/null; then\n  while [ ! -e '" + (s.root / "release").string() +
                                       "' ]; do [ -d '" + s.root.string() +
                                       "' ] || exit 1; sleep 0.05; done\nfi\n"
                                       "touch \"${1%.gp}.png\" \"${1%.gp}.svg\"\nexit 0\n");  // draws its plot
    std::filesystem::permissions(bin / "gnuplot", std::filesystem::perms::owner_all);
    environment_ = "PATH='" + bin.string() + "':\"$PATH\"";
    pid_ = s.Start(arguments, "held", environment_);
    while (!std::filesystem::exists(s.root / "held")) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        FAIL("the run to hold ended before its first plot:\n" << SlurpFile(s.root / "held.err"));
      }
      ::usleep(20000);
    }
  }
  ~HeldRun() {
    Release();
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  pid_t pid() const { return pid_; }
  const std::string& environment() const { return environment_; }
  /// Lets the held gnuplot call return (also after its clutchopt was killed).
  void Release() {
    if (released_) return;
    released_ = true;
    std::ofstream(s_.root / "release") << "go\n";
  }
  /// Releases the run and returns its exit code.
  int Finish() {
    Release();
    const int code = CliScratch::Wait(pid_);
    pid_ = -1;
    return code;
  }
  /// Kills the run (kill -9) while it is held; its stand-in gnuplot stays blocked.
  void Kill() {
    REQUIRE(::kill(pid_, SIGKILL) == 0);
    CHECK(CliScratch::Wait(pid_) == -1);
    pid_ = -1;
  }

 private:
  const CliScratch& s_;
  std::string environment_;
  pid_t pid_ = -1;
  bool released_ = false;
};

}  // namespace clutchopt::testing
