#include "studies/engine/local_evaluation.hpp"

#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <exception>

#include "studies/engine/case_engine.hpp"

namespace clutchopt::engine {

struct LocalEvaluation::Arena {
  explicit Arena(int threads)
      : parallelism(oneapi::tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads) + 1),
        arena(threads, 0) {}
  oneapi::tbb::global_control parallelism;  // the workers plus the collecting thread
  oneapi::tbb::task_arena arena;            // `threads` slots, none reserved for the collector
};

LocalEvaluation::LocalEvaluation(const CaseSection& section, PendingCases& pending, int threads,
                                 const std::string& worker_prefix)
    : pending_(pending) {
  // Here, not in a task: an exception escaping an enqueued task ends the process.
  output_columns_ = section.OutputColumns();
  const int workers = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)), pending.size()));
  if (workers == 0) return;
  arena_ = std::make_unique<Arena>(workers);
  running_ = workers;
  for (int t = 0; t < workers; ++t)
    arena_->arena.enqueue([this, &section, worker = worker_prefix + std::to_string(t + 1)] {
      for (;;) {
        const std::size_t k = pending_.Take();
        if (k >= pending_.size()) break;
        const std::int64_t id = pending_.id(k);
        CaseRecord record;
        try {
          record = EvaluateCase(section, output_columns_, id, section.CaseInputs(id), worker);
        } catch (const std::exception& error) {
          record = CaseRecord{};
          record.id = id;
          record.worker = worker;
          record.error = std::string("inputs: ") + error.what();
        }
        std::lock_guard<std::mutex> lock(mutex_);
        finished_.push_back(std::move(record));
        // Waking the collector for every record cost a futex call and two context switches
        // a case, about 15 % of a quasi-static DOE's CPU (docs/benchmarks.md): it is woken
        // once a batch is ready, and otherwise finds the records when its wait times out.
        if (finished_.size() == kWakeBatch) wake_.notify_one();
      }
      std::lock_guard<std::mutex> lock(mutex_);
      --running_;
      wake_.notify_all();
    });
}

LocalEvaluation::~LocalEvaluation() { Stop(); }

void LocalEvaluation::Collect(std::vector<CaseRecord>& records, std::chrono::milliseconds wait) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (finished_.size() < kWakeBatch && running_ > 0)
    wake_.wait_for(lock, wait, [this] { return finished_.size() >= kWakeBatch || running_ == 0; });
  for (CaseRecord& record : finished_) records.push_back(std::move(record));
  finished_.clear();
}

void LocalEvaluation::Stop() {
  pending_.Close();
  std::unique_lock<std::mutex> lock(mutex_);
  wake_.wait(lock, [this] { return running_ == 0; });
}

}  // namespace clutchopt::engine
