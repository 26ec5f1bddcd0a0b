// The JSON type of summaries and CLI output, declared only: headers that name Json in
// declarations (a function returning or taking one) include this; code that builds, reads
// or copies JSON includes studies/io/json.hpp. nlohmann::ordered_json keeps keys in the order
// they were written, so a summary reads top-down as the code builds it.
#pragma once

#include <nlohmann/json_fwd.hpp>

namespace clutchopt {
using Json = nlohmann::ordered_json;
}
