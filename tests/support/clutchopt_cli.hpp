// Running the `clutchopt` executable from a test (CLUTCHOPT_EXECUTABLE, set by
// tests/CMakeLists.txt) in a scratch folder: the command and its stderr go into the test's
// report, and a run killed by a signal fails the test whatever the caller checks next.
#pragma once

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/support/run_command.hpp"

namespace clutchopt::testing {

/// `clutchopt ARGUMENTS` (shell syntax) run in `folder`.
inline CommandResult RunClutchopt(const std::string& arguments, const std::filesystem::path& folder) {
  const CommandResult run = RunCommand("'" CLUTCHOPT_EXECUTABLE "' " + arguments, folder);
  INFO("clutchopt " << arguments << "\nstderr: " << run.stderr_text);
  CHECK_FALSE(run.signalled);
  return run;
}

/// A whole file as text; empty when it cannot be read.
inline std::string ReadTextFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace clutchopt::testing
