// JSON for summaries and CLI output: the whole of nlohmann/json, for code that builds, reads
// or copies Json values (the alias itself is in studies/io/json_fwd.hpp).
#pragma once

#include <nlohmann/json.hpp>

#include "studies/io/json_fwd.hpp"
