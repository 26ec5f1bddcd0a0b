// Parsing a TOML input file (a parameter or study file) into a toml++ table, within the
// limits of studies/io/parameter_file.hpp (kMaxTomlFileBytes, kMaxTomlNesting). Apart from
// parameter_file.hpp so that headers which only name the parameters do not parse toml++.
#pragma once

#include <string>

#include <toml++/toml.h>

namespace clutchopt {

/// Parses a TOML file, turning a syntax error into InputError with file and line. Refuses
/// what ReadInputFile refuses (limit kMaxTomlFileBytes) and nesting deeper than
/// kMaxTomlNesting before parsing; a UTF-8 byte-order mark is skipped.
toml::table ParseTomlFile(const std::string& path);

/// Throws InputError ("file:line: key: 0x10 is not a decimal integer ...") for the first
/// integer anywhere in `table` written in hexadecimal, octal or binary. TOML allows them,
/// but clutchopt reads every number as a plain decimal (the command line too,
/// studies/cli/decimal_options.hpp): "0o10" for eight is a slip more often than a wish.
/// ParseTomlFile calls it; so does the runner for values set on the command line (file
/// empty: the message says "command line: "); `prefix` goes in front of the key names.
void RefuseNonDecimalIntegers(const toml::table& table, const std::string& file, const std::string& prefix = "");

}  // namespace clutchopt
