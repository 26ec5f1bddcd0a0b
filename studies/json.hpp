// JSON for summaries and CLI output: nlohmann::ordered_json keeps keys in the order they
// were written, so a summary reads top-down as the code builds it.
#pragma once

#include <nlohmann/json.hpp>

namespace clutchopt {
using Json = nlohmann::ordered_json;
}
