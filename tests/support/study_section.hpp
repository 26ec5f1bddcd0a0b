// A section of a study file parsed from text, for the tests that read one section's spec
// directly (no executable): the first [[KIND]] table of the text as a TomlContext, with the
// file name its messages carry. The parsed root lives as long as this object, so a context
// from Context() is valid while it does.
#pragma once

#include <string>
#include <string_view>
#include <utility>

#include <toml++/toml.h>

#include "studies/io/toml_fields.hpp"

namespace clutchopt::testing {

class StudySection {
 public:
  explicit StudySection(const std::string& text, std::string file = "study.toml")
      : root_(toml::parse(std::string_view(text), std::string_view(file))), file_(std::move(file)) {}

  /// The first [[KIND]] table, named "KIND[1]" in messages.
  TomlContext Context(const std::string& kind) const { return TomlContext{*root_[kind][0].as_table(), file_, kind + "[1]"}; }

 private:
  toml::table root_;
  std::string file_;
};

}  // namespace clutchopt::testing
