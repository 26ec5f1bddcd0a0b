// Parsing a TOML input file (a parameter or study file) into a toml++ table, within the
// limits of studies/parameter_file.hpp (kMaxTomlFileBytes, kMaxTomlNesting). Apart from
// parameter_file.hpp so that headers which only name the parameters do not parse toml++.
#pragma once

#include <string>

#include <toml++/toml.h>

namespace clutchopt {

/// Parses a TOML file, turning a syntax error into InputError with file and line. Refuses
/// what ReadInputFile refuses (limit kMaxTomlFileBytes) and nesting deeper than
/// kMaxTomlNesting before parsing; a UTF-8 byte-order mark is skipped.
toml::table ParseTomlFile(const std::string& path);

}  // namespace clutchopt
