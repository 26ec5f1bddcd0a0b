// A section's finished cases visited one at a time, in id order: what a many-case kind whose
// products need every case (a [[montecarlo]] of 10^6 samples) reads them from, so that the
// records are never all held in memory. The kind keeps what it needs of each record (its
// outputs as numbers, 8 bytes a case an output) and may make several passes (one for the
// statistics, one for cases.csv).
//
//   StoredRecords stream(store, "fail_safe");            // from cases.sqlite (case_store.hpp)
//   RecordsInMemory stream(records);                     // records a test or a bench holds
//   stream.ForEach([&](const CaseRecord& r) { ... });    // one pass, by id
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <vector>

#include "studies/engine/case_section.hpp"

namespace clutchopt::engine {

class RecordStream {
 public:
  virtual ~RecordStream() = default;
  /// Calls `visit` once for each record, ordered by case id. The record lives only for the
  /// call. Each call is a new pass over the same records.
  virtual void ForEach(const std::function<void(const CaseRecord&)>& visit) const = 0;
};

/// Records held in memory, visited by id (stable for equal ids, as OrderedRecords).
class RecordsInMemory final : public RecordStream {
 public:
  /// `records` must outlive this stream.
  explicit RecordsInMemory(const std::vector<CaseRecord>& records) {
    ordered_.reserve(records.size());
    for (const auto& r : records) ordered_.push_back(&r);
    std::stable_sort(ordered_.begin(), ordered_.end(), [](const auto* a, const auto* b) { return a->id < b->id; });
  }
  void ForEach(const std::function<void(const CaseRecord&)>& visit) const override {
    for (const CaseRecord* r : ordered_) visit(*r);
  }

 private:
  std::vector<const CaseRecord*> ordered_;
};

}  // namespace clutchopt::engine
