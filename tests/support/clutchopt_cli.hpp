// Running the `clutchopt` executable from a test (CLUTCHOPT_EXECUTABLE, set by
// tests/CMakeLists.txt) in a scratch folder: the command and its stderr go into the test's
// report, and a run killed by a signal fails the test whatever the caller checks next.
// ReadTextFile (tests/support/text_file.hpp) comes with it.
#pragma once

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "tests/support/run_command.hpp"
#include "tests/support/text_file.hpp"

namespace clutchopt::testing {

/// `clutchopt ARGUMENTS` (shell syntax) run in `folder`.
inline CommandResult RunClutchopt(const std::string& arguments, const std::filesystem::path& folder) {
  const CommandResult run = RunCommand("'" CLUTCHOPT_EXECUTABLE "' " + arguments, folder);
  INFO("clutchopt " << arguments << "\nstderr: " << run.stderr_text);
  CHECK_FALSE(run.signalled);
  return run;
}

/// `clutchopt run STUDY_FILE --out out` in `folder` is refused as bad input: exit code 2,
/// `message` in its stderr, and no `out` folder written.
inline void CheckRunRefused(const std::filesystem::path& folder, const std::string& study_file, const std::string& message) {
  const CommandResult run = RunClutchopt("run " + study_file + " --out out", folder);
  INFO("stderr: " << run.stderr_text);
  CHECK(run.exit_code == 2);
  CHECK(run.stderr_text.find(message) != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(folder / "out"));
}

}  // namespace clutchopt::testing
