// The MPI ranks of a run, or one process. Built with MPI (CLUTCHOPT_HAVE_MPI) and started by
// mpirun/mpiexec (OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK in the environment), a Cluster
// initialises MPI and finalises it when destroyed; otherwise it is one process of rank 0.
//
// Protocol (rank 0 owns the case database and hands out work; dynamic load balancing):
//   rank 0 -> worker   kWork: a chunk of cases (section index, ids, inputs) to evaluate
//   worker -> rank 0   kResults: the chunk's finished records; the worker is then idle
//   rank 0 -> worker   kStop: the study is over (sent only to idle workers)
// Every worker starts idle, waiting for kWork. Only rank 0's main thread calls MPI.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "studies/engine/case_section.hpp"

namespace clutchopt::engine {

/// Cases sent to a worker: their section (index among the study's many-case sections in file
/// order, so every rank addresses the same CaseSection), ids and inputs.
struct WorkChunk {
  int section_index = 0;
  std::vector<std::int64_t> ids;
  std::vector<std::vector<double>> inputs;  ///< one per id, as CaseInputs(id)
};

class Cluster {
 public:
  /// Joins the MPI job when started by mpirun and built with MPI; else a single process.
  Cluster();
  /// Rank 0: stops idle workers (MPI_Abort if one is still busy: an error interrupted a round);
  /// then finalises MPI.
  ~Cluster();
  Cluster(const Cluster&) = delete;
  Cluster& operator=(const Cluster&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  /// True with more than one rank.
  bool distributed() const { return size_ > 1; }

  // Rank 0.
  void SendWork(int worker, const WorkChunk& chunk);
  /// Receives one worker's results if a message is waiting (non-blocking); true when it did.
  bool PollResults(int& worker, std::vector<CaseRecord>& records);
  bool busy(int worker) const { return busy_[static_cast<std::size_t>(worker)]; }
  /// Sends kStop to every worker (idempotent); MPI_Abort with `abort_code` (the job's exit
  /// code) if one is busy.
  void StopWorkers(int abort_code = 1);

  // Workers.
  /// Blocks for the next message: true with work, false on kStop.
  bool ReceiveWork(WorkChunk& chunk);
  void SendResults(const std::vector<CaseRecord>& records);

 private:
  int rank_ = 0;
  int size_ = 1;
  bool initialised_ = false;
  bool stopped_ = false;
  std::vector<bool> busy_;
};

}  // namespace clutchopt::engine
