// The evaluation threads of one process: `threads` workers of a oneTBB task arena, each
// taking the next pending case from the section's shared counter (PendingCases, which the
// MPI dispatcher of case_engine.cpp draws chunks from too) and handing its record to the
// collecting thread, which commits and reports while they run.
//
//   PendingCases pending(ids);
//   LocalEvaluation local(section, pending, threads, "thread ");
//   while (...) local.Collect(records, std::chrono::milliseconds(50));  // the collector
//   local.Stop();  // no new case starts; returns once the running ones are done
//
// The arena is created with no slot reserved for the collecting thread, and a
// global_control admits `threads` oneTBB workers while it lives (oneTBB's default pool has
// one worker fewer than the machine's cores, so --jobs 2 on 2 cores would otherwise get
// one). The workers stay in oneTBB's pool between rounds (the generations of [[pareto]]).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "studies/engine/case_section.hpp"

namespace clutchopt::engine {

/// The ids of one round still to evaluate, handed out one at a time (threads) or in chunks
/// (MPI ranks) from one atomic counter.
class PendingCases {
 public:
  explicit PendingCases(std::vector<std::int64_t> ids) : ids_(std::move(ids)) {}
  std::size_t size() const { return ids_.size(); }
  std::int64_t id(std::size_t k) const { return ids_[k]; }
  /// The position of the next `count` ids (those below size() are valid).
  std::size_t Take(std::size_t count = 1) { return next_.fetch_add(count); }
  /// Ids not yet handed out.
  std::size_t Remaining() const { return ids_.size() - std::min(ids_.size(), next_.load()); }
  /// Hands out nothing more.
  void Close() { next_.store(ids_.size()); }

 private:
  std::vector<std::int64_t> ids_;
  std::atomic<std::size_t> next_{0};
};

class LocalEvaluation {
 public:
  /// Starts min(threads, pending.size()) workers; their records name them
  /// `worker_prefix` + 1, 2, ...
  LocalEvaluation(const CaseSection& section, PendingCases& pending, int threads, const std::string& worker_prefix);
  ~LocalEvaluation();
  LocalEvaluation(const LocalEvaluation&) = delete;
  LocalEvaluation& operator=(const LocalEvaluation&) = delete;

  /// Appends the records finished since the last call to `records`; waits up to `wait`
  /// while fewer than kWakeBatch are ready and a worker still runs.
  void Collect(std::vector<CaseRecord>& records, std::chrono::milliseconds wait);
  /// Closes `pending` and waits for the cases already started. Idempotent.
  void Stop();

 private:
  static constexpr std::size_t kWakeBatch = 64;  ///< records that wake a waiting collector
  struct Arena;  // oneTBB's arena and control, kept out of this header
  PendingCases& pending_;
  std::vector<std::string> output_columns_;  ///< the section's, built once on the constructing thread
  std::unique_ptr<Arena> arena_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<CaseRecord> finished_;
  int running_ = 0;  ///< workers not yet returned (guarded by mutex_)
};

}  // namespace clutchopt::engine
