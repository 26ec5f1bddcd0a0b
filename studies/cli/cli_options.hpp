// Options shared by the subcommands: --params FILE and repeated --set name=value.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "studies/io/parameter_file.hpp"
#include "studies/io/text.hpp"

namespace clutchopt {

/// CLI11 check for a path option (--out, --params): an empty value ("--out ''", e.g. an
/// unset shell variable) is refused with exit 2 instead of being read as "not given" and
/// falling back to a default folder or the default parameters.
inline const CLI::Validator kNonEmptyPath(
    [](std::string& value) { return value.empty() ? std::string("an empty path; allowed: a file or folder name") : std::string(); },
    "", "NON_EMPTY_PATH");

/// CLI11 check for a free-text option that goes into summary.json (--title, a CSV column name):
/// text that is not UTF-8 is refused with exit 2 before any work (JSON holds UTF-8 only; it
/// failed after the work with the JSON library's own message).
inline const CLI::Validator kUtf8Text(
    [](std::string& value) {
      const std::size_t bad = FirstInvalidUtf8(value);
      return bad == std::string::npos ? std::string()
                                      : "not valid UTF-8 (byte " + std::to_string(bad + 1) + "); allowed: UTF-8 text";
    },
    "", "UTF8_TEXT");

struct ParameterOptions {
  std::string params_file;
  std::vector<std::string> assignments;

  void AddTo(CLI::App& command) {
    command.add_option("--params", params_file,
                       "TOML parameter file (keys: `clutchopt params`; lengths also as NAME_mm in mm)")
        ->check(kNonEmptyPath);
    command.add_option("--set", assignments, "override one parameter, e.g. --set spring.stiffness=7e4 "
                       "(also parameter_set=, diaphragm=, piston_arm_model=)")
        ->take_all();
  }
  /// The files these options read (for OutputDirectory's input check).
  std::vector<std::filesystem::path> Inputs() const {
    if (params_file.empty()) return {};
    return {params_file};
  }
  /// Parameter file first, then --set in order; validated.
  ResolvedParameters Resolve(ParameterBuilder builder = {}) const {
    if (!params_file.empty()) builder.AddFile(params_file);
    for (const auto& assignment : assignments) builder.AddAssignment(assignment);
    return builder.Resolve();
  }
};

}  // namespace clutchopt
