// The table of the section kinds a study file may contain, by array-of-tables key
// ([[doe]] → "doe"): one line per kind in studies/section_kinds.cpp.
#pragma once

#include <map>
#include <string>

#include "studies/kinds/section_kind.hpp"

namespace clutchopt {

/// Every built-in kind by its study-file key.
std::map<std::string, StudySectionKind> BuiltInSectionKinds();

}  // namespace clutchopt
