// The checksum of one recorded case: FNV-1a 64 (studies/engine/fnv_hash.hpp) over its
// section, case id, status, error text, inputs and outputs as stored (NaN as NULL, -0.0 as
// 0.0, texts up to a NUL: AsStored), kept beside the row in the work database's
// case_checksums table. --resume recomputes it from the row: a done case whose stored
// values were changed after it was written (by hand, a script, a spreadsheet round trip) is
// refused. Not cryptographic: whoever edits a row and recomputes the checksum with this
// rule is not detected (docs/reliability.md). The seconds and worker columns are not covered
// (they are not results).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "studies/engine/case_section.hpp"
#include "studies/engine/fnv_hash.hpp"

namespace clutchopt::engine {

/// The checksum of `record` of `section` (16 hex digits), of the values as the database
/// gives them back: a record before it is stored (after AsStored) and the same row read
/// from the file have the same checksum.
inline std::string CaseChecksum(const std::string& section, const CaseRecord& record) {
  std::string bytes = section;
  bytes += '\0';
  const auto append_bits = [&bytes](const void* data, std::size_t size) {
    bytes.append(static_cast<const char*>(data), size);
  };
  const std::int64_t id = record.id;
  append_bits(&id, sizeof id);
  bytes += record.done ? "done" : "failed";
  bytes += '\0';
  const std::string error = record.done ? std::string() : std::string(record.error.c_str());  // up to a NUL, as stored
  bytes += error;
  bytes += '\0';
  const auto append_value = [&](double value) {
    if (std::isnan(value)) {
      bytes += "\x01NULL\x01\x01\x01";  // 8 bytes: a NULL (NaN) column, whatever the NaN's bits
      return;
    }
    const double stored = value == 0.0 ? 0.0 : value;  // -0.0 comes back as 0.0
    append_bits(&stored, sizeof stored);
  };
  const std::uint64_t inputs = record.inputs.size(), outputs = record.done ? record.outputs.size() : 0;
  append_bits(&inputs, sizeof inputs);
  for (const double value : record.inputs) append_value(value);
  append_bits(&outputs, sizeof outputs);
  if (record.done)
    for (const double value : record.outputs) append_value(value);
  return Fnv1a64Hex(bytes);
}

}  // namespace clutchopt::engine
