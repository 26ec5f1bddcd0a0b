#include "studies/engine/case_engine.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>
#include <csignal>
#include <thread>

#include "studies/engine/local_evaluation.hpp"
#include "studies/engine/progress.hpp"
#include "studies/io/stop_request.hpp"
#include "model/format_number.hpp"

namespace clutchopt::engine {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// Work per MPI chunk, s: long enough that a message round trip (~10 us) is negligible, short
// enough that the last chunks do not leave ranks idle for long.
constexpr double kChunkWork_s = 0.2;

}  // namespace

std::optional<ImpossibleRow> ChangedRecordedInput(const SectionInfo& info, const CaseSection& section,
                                                  const CaseRecord& record) {
  CaseRecord expected;
  expected.id = record.id;
  expected.done = true;
  if (record.done) {
    expected.inputs = section.CaseInputs(record.id);
  } else {
    // A failed case holds NULL inputs only when they could not be computed: if the study
    // computes them now, the recorded ones must be those (an invented failure with NULL
    // inputs would otherwise pass).
    try {
      expected.inputs = section.CaseInputs(record.id);
    } catch (const std::exception&) {
      return std::nullopt;
    }
  }
  expected = AsStored(info, std::move(expected));
  for (std::size_t k = 0; k < info.input_columns.size(); ++k) {
    const double stored = k < record.inputs.size() ? record.inputs[k] : std::numeric_limits<double>::quiet_NaN();
    const double wanted = expected.inputs[k];
    if (stored == wanted || (std::isnan(stored) && std::isnan(wanted))) continue;
    return ImpossibleRow{info.section, std::to_string(record.id),
                         std::string(record.done ? "a done" : "a failed") + " case whose input column " +
                             info.input_columns[k] + " holds " + (std::isnan(stored) ? std::string("NULL") : FormatNumber(stored)) +
                             ", not " + FormatNumber(wanted) + ", the value this study gives case " +
                             std::to_string(record.id)};
  }
  return std::nullopt;
}

namespace {

// A failed record of case `id` for an error that came before its evaluation.
CaseRecord FailedBeforeEvaluation(std::int64_t id, std::vector<double> inputs, const std::string& worker,
                                  const std::exception& error) {
  CaseRecord record;
  record.id = id;
  record.worker = worker;
  record.inputs = std::move(inputs);
  record.error = error.what();
  if (record.error.empty()) record.error = "failed (exception without a message)";
  return record;
}

}  // namespace

CaseRecord EvaluateCase(const CaseSection& section, std::int64_t id, std::vector<double> inputs,
                        const std::string& worker) {
  std::vector<std::string> columns;
  try {
    columns = section.OutputColumns();
  } catch (const std::exception& error) {  // a failed case, as when Evaluate throws
    return FailedBeforeEvaluation(id, std::move(inputs), worker, error);
  }
  return EvaluateCase(section, columns, id, std::move(inputs), worker);
}

CaseRecord EvaluateCase(const CaseSection& section, const std::vector<std::string>& columns, std::int64_t id,
                        std::vector<double> inputs, const std::string& worker) {
  CaseRecord record;
  record.id = id;
  record.worker = worker;
  record.inputs = std::move(inputs);
  const auto start = Clock::now();
  try {
    std::vector<double> outputs = section.Evaluate(id, record.inputs);
    if (outputs.size() != columns.size())
      throw std::logic_error("the section returned " + std::to_string(outputs.size()) + " outputs for " +
                             std::to_string(columns.size()) + " columns");
    for (std::size_t k = 0; k < outputs.size(); ++k)
      if (!std::isfinite(outputs[k]))
        throw std::runtime_error("output " + columns[k] + " is not finite (" + std::to_string(outputs[k]) + ")");
    record.outputs = std::move(outputs);
    record.done = true;
  } catch (const StopRequested&) {  // neither done nor failed: evaluated again by --resume
    record.done = false;
    record.stopped = true;
    // Never recorded: the engine drops stopped records, an MPI worker's too (cluster.cpp).
    record.error = "stopped by a signal before the case ended";
  } catch (const std::exception& error) {
    record.done = false;
    record.error = error.what();
    if (record.error.empty()) record.error = "failed (exception without a message)";
  } catch (...) {
    record.done = false;
    record.error = "failed (unknown exception)";
  }
  record.seconds = SecondsSince(start);
  return record;
}

CaseEngine::CaseEngine(CaseStore* store, Cluster* cluster, EngineOptions options)
    : store_(store), cluster_(cluster), options_(options) {
  const bool distributed = cluster_ && cluster_->distributed();
  threads_ = options_.jobs > 0 ? options_.jobs
                               : (distributed ? 1 : std::max(1, static_cast<int>(std::thread::hardware_concurrency())));
}

std::vector<CaseRecord> CaseEngine::RunAllCases(const SectionInfo& info, int section_index,
                                                const CaseSection& section) {
  std::vector<std::int64_t> ids(static_cast<std::size_t>(section.CaseCount()));
  for (std::size_t k = 0; k < ids.size(); ++k) ids[k] = static_cast<std::int64_t>(k);
  std::vector<CaseRecord> records = RunCases(info, section_index, section, ids);
  FinishSection(info);
  return records;
}

std::vector<CaseRecord> CaseEngine::RunCases(const SectionInfo& info, int section_index, const CaseSection& section,
                                             const std::vector<std::int64_t>& ids) {
  for (const std::int64_t id : ids)
    if (id < 0 || id >= section.CaseCount())
      throw std::logic_error("section " + info.section + ": case id " + std::to_string(id) + " outside 0 .. " +
                             std::to_string(section.CaseCount() - 1));
  const std::set<std::int64_t> wanted(ids.begin(), ids.end());
  // The section's records: those of an earlier (resumed) run read from the store once, at the
  // section's first round, then every case finished here as the store holds it (AsStored).
  // The records returned come from here, so the products are those of a run that read them
  // all back, without reading back what was just written.
  auto [section_records, first_time] = records_.try_emplace(info.section);
  std::map<std::int64_t, CaseRecord>& known = section_records->second;
  std::set<std::int64_t>& unchecked = recorded_unchecked_[info.section];
  if (first_time && store_)
    for (CaseRecord& record : store_->Read(info.section)) {
      unchecked.insert(record.id);  // failed ones too: their inputs, if computable, are the section's
      known.emplace(record.id, std::move(record));
    }
  // A recorded case's inputs must be the section's at this round (a kind's rounds may set them).
  for (const std::int64_t id : wanted)
    if (unchecked.erase(id))
      if (auto changed = ChangedRecordedInput(info, section, known.at(id))) throw RecordedInputChanged(std::move(*changed));
  std::int64_t failed_recorded = 0;  // of the whole section, before this round
  for (const auto& [id, record] : known)
    if (!record.done) ++failed_recorded;
  std::vector<std::int64_t> pending_ids;
  for (const std::int64_t id : wanted)
    if (!known.count(id)) pending_ids.push_back(id);
  Evaluate(info, section_index, section, std::move(pending_ids), static_cast<std::int64_t>(known.size()), failed_recorded,
           &known);
  std::vector<CaseRecord> records;
  for (const std::int64_t id : wanted) records.push_back(known.at(id));
  return records;
}

SectionCounts CaseEngine::RecordAllCases(const SectionInfo& info, int section_index, const CaseSection& section) {
  if (!store_) throw std::logic_error("CaseEngine::RecordAllCases: no case store to record into");
  // Only the ids and the failures of an earlier (resumed) run are read: 8 bytes a case.
  const std::vector<std::int64_t> recorded = store_->RecordedIds(info.section);
  const std::int64_t failed_recorded = store_->FailedCount(info.section);
  std::vector<std::int64_t> pending_ids;
  pending_ids.reserve(static_cast<std::size_t>(section.CaseCount()) - std::min(recorded.size(), static_cast<std::size_t>(section.CaseCount())));
  auto next_recorded = recorded.begin();
  for (std::int64_t id = 0; id < section.CaseCount(); ++id) {
    while (next_recorded != recorded.end() && *next_recorded < id) ++next_recorded;
    if (next_recorded == recorded.end() || *next_recorded != id) pending_ids.push_back(id);
  }
  const std::int64_t already = section.CaseCount() - static_cast<std::int64_t>(pending_ids.size());
  const std::int64_t failed_now =
      Evaluate(info, section_index, section, std::move(pending_ids), already, failed_recorded, nullptr);
  FinishSection(info);
  return {section.CaseCount(), failed_recorded + failed_now};
}

std::int64_t CaseEngine::Evaluate(const SectionInfo& info, int section_index, const CaseSection& section,
                                  std::vector<std::int64_t> pending_ids, std::int64_t already, std::int64_t failed_recorded,
                                  std::map<std::int64_t, CaseRecord>* keep) {
  // One progress line for the section over all its rounds: created by the first round,
  // counting against CaseCount(); FinishSection prints its last line.
  SectionProgress* progress = nullptr;
  if (options_.progress) {
    auto [entry, first_round] = progress_.try_emplace(info.section);
    progress = &entry->second;
    if (first_round) {
      if (already > 0)
        std::fprintf(options_.progress_stream, "  %s: %lld of %lld cases already recorded\n", info.section.c_str(),
                     static_cast<long long>(already), static_cast<long long>(section.CaseCount()));
      progress->line.emplace(info.section, section.CaseCount(), already, options_.progress_stream);
      progress->failed = failed_recorded;
    }
  }

  // This process's threads (LocalEvaluation, on oneTBB) and, under MPI, the worker ranks
  // (next_chunk) take their cases from one counter, `pending`.
  PendingCases pending(std::move(pending_ids));
  const bool distributed = cluster_ && cluster_->distributed();
  LocalEvaluation local(section, pending, threads_, distributed ? "rank 0 thread " : "thread ");

  // The main thread: hands chunks to worker ranks, collects, commits, reports.
  std::vector<CaseRecord> batch;
  std::size_t collected = 0;
  std::int64_t failed_now = 0;
  double cost_sum_s = 0.0;
  std::size_t cost_count = 0;
  auto next_chunk = [&](WorkChunk& chunk) {
    const std::size_t remaining = pending.Remaining();
    const std::size_t threads = std::min<std::size_t>(static_cast<std::size_t>(threads_), pending.size());
    const std::size_t ranks = static_cast<std::size_t>(cluster_->size() - 1) + threads;
    std::size_t size = 1;
    if (cost_count > 0) {
      const double mean_s = std::max(cost_sum_s / static_cast<double>(cost_count), 1e-9);
      size = static_cast<std::size_t>(std::max(1.0, std::floor(kChunkWork_s / mean_s)));
    }
    size = std::max<std::size_t>(1, std::min(size, remaining / (2 * ranks)));
    const std::size_t first = pending.Take(size);
    chunk.section_index = section_index;
    chunk.ids.clear();
    chunk.inputs.clear();
    for (std::size_t k = first; k < std::min(first + size, pending.size()); ++k) {
      chunk.ids.push_back(pending.id(k));
      chunk.inputs.push_back(section.CaseInputs(pending.id(k)));
    }
    return !chunk.ids.empty();
  };
  bool stopped_cases = false;  ///< a case cut short by a stop was collected (not recorded)
  auto take = [&](std::vector<CaseRecord>& records) {
    for (CaseRecord& record : records) {
      if (record.stopped) {
        stopped_cases = true;
        continue;
      }
      if (!record.done) {
        ++failed_now;
        if (progress) ++progress->failed;
      }
      cost_sum_s += record.seconds;
      ++cost_count;
      batch.push_back(store_ ? AsStored(info, std::move(record)) : std::move(record));
    }
    collected += records.size();
    records.clear();
  };
  // Finished cases go into the store's open transaction in blocks of kAppendRows while the
  // cases run (on this thread, idle between collections), so that little is left to insert
  // when the last case is done; a new database takes them once it is created (Ready), and
  // until then they wait in `batch`. They are committed (durable against kill -9) at least
  // every commit_interval_s and at the end. Without `keep` (RecordAllCases) a record is
  // dropped once appended: memory stays flat however many cases run.
  constexpr std::size_t kAppendRows = 256;
  auto append = [&] {
    if (store_) store_->Append(info.section, batch);
    if (keep)
      for (CaseRecord& record : batch) {
        const std::int64_t id = record.id;
        (*keep)[id] = std::move(record);
      }
    evaluated_ += static_cast<std::int64_t>(batch.size());
    batch.clear();
  };
  try {
    WorkChunk chunk;
    if (distributed)
      for (int worker = 1; worker < cluster_->size(); ++worker)
        if (next_chunk(chunk)) cluster_->SendWork(worker, chunk);
    auto last_commit = Clock::now();
    std::vector<CaseRecord> received;
    // A clean stop: the cases finished so far are committed, the rest run on --resume.
    const auto stop = [&](int signal) {
      local.Stop();
      local.Collect(received, std::chrono::milliseconds(0));
      take(received);
      append();
      if (store_) store_->Commit();
      throw StopRequested(signal, "stopped by " + SignalName(signal) + " in section '" + info.section + "': " +
                                      std::to_string(evaluated_) + " case(s) evaluated by this run are kept in the case "
                                      "database; nothing was replaced: continue with the same command and --resume");
    };
    while (collected < pending.size()) {
      if (const int signal = StopSignal()) stop(signal);
      local.Collect(received, distributed ? std::chrono::milliseconds(1) : std::chrono::milliseconds(50));
      take(received);
      if (distributed) {
        int worker = 0;
        while (cluster_->PollResults(worker, received)) {
          take(received);
          if (next_chunk(chunk)) cluster_->SendWork(worker, chunk);
        }
      }
      const bool store_ready = !store_ || store_->Ready();
      if (store_ready && batch.size() >= kAppendRows) append();
      if (store_ready && SecondsSince(last_commit) >= options_.commit_interval_s) {
        append();
        if (store_) store_->Commit();
        last_commit = Clock::now();
      }
      if (progress) progress->line->Update(progress->done + static_cast<std::int64_t>(collected), progress->failed);
    }
    // The last cases cut short by a stop: the section is not complete.
    if (stopped_cases) stop(StopSignal() != 0 ? StopSignal() : SIGTERM);
    local.Stop();
    append();  // waits for a database still being created
    if (store_) store_->Commit();
  } catch (...) {
    local.Stop();
    // The cases appended but not committed may have been rolled back: read the section from
    // the store again should this engine be asked for it after the error.
    if (store_) records_.erase(info.section);
    throw;
  }
  if (progress) progress->done += static_cast<std::int64_t>(collected);
  return failed_now;
}

void CaseEngine::FinishSection(const SectionInfo& info) {
  // With a store, a later round would read the section back: free its records (10^5 of them
  // in a large design) once the section is done.
  if (store_) records_.erase(info.section);
  recorded_unchecked_.erase(info.section);
  const auto found = progress_.find(info.section);
  if (found == progress_.end()) return;
  found->second.line->Finish(found->second.done, found->second.failed);
  progress_.erase(found);
}

void ServeCases(Cluster& cluster, const std::vector<const CaseSection*>& sections) {
  const std::string worker = "rank " + std::to_string(cluster.rank());
  WorkChunk chunk;
  std::vector<CaseRecord> records;
  while (cluster.ReceiveWork(chunk)) {
    if (chunk.section_index < 0 || static_cast<std::size_t>(chunk.section_index) >= sections.size())
      throw std::logic_error("MPI: work for an unknown section");
    const CaseSection& section = *sections[static_cast<std::size_t>(chunk.section_index)];
    records.clear();
    try {
      const std::vector<std::string> columns = section.OutputColumns();
      for (std::size_t k = 0; k < chunk.ids.size(); ++k)
        records.push_back(EvaluateCase(section, columns, chunk.ids[k], std::move(chunk.inputs[k]), worker));
    } catch (const std::exception& error) {  // the chunk's cases fail, as when Evaluate throws
      records.clear();
      for (std::size_t k = 0; k < chunk.ids.size(); ++k)
        records.push_back(FailedBeforeEvaluation(chunk.ids[k], std::move(chunk.inputs[k]), worker, error));
    }
    cluster.SendResults(records);
  }
}

}  // namespace clutchopt::engine
