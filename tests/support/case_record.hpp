// A case record of the study engine as the engine tests write them by hand: id, whether
// it is done, its inputs and outputs in SI units and the failed case's message.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "studies/engine/case_section.hpp"

namespace clutchopt::testing {

inline engine::CaseRecord MakeCaseRecord(std::int64_t id, bool done, std::vector<double> inputs, std::vector<double> outputs,
                                         std::string error = "") {
  engine::CaseRecord r;
  r.id = id;
  r.done = done;
  r.inputs = std::move(inputs);
  r.outputs = std::move(outputs);
  r.error = std::move(error);
  return r;
}

}  // namespace clutchopt::testing
