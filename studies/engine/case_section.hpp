// The contract between a section kind that has many evaluations and the study engine.
//
// A case is (section, case id, inputs) -> outputs or a failure. A section kind describes its
// cases through CaseSection; the engine (studies/engine/) evaluates them on threads or MPI
// ranks, records them in the case database (cases.sqlite) and hands the finished records back,
// ordered by case id (in memory, or streamed back from the database: record_stream.hpp), so
// that the kind writes its products (CSV, plots, summary) from them.
//
// Rules a CaseSection obeys, so that serial, threaded, MPI and resumed runs give the same rows:
// - CaseInputs(id) and Evaluate(id, inputs) depend only on the section's spec and on `id`
//   (a random draw is seeded from the id, never from the order or the thread);
// - Evaluate is const and thread-safe (no shared mutable state);
// - Evaluate throws (any std::exception) for a failed case; the engine also records a case
//   whose outputs are not all finite as failed;
// - Signature() changes whenever anything that changes the cases changes (the engine refuses
//   --resume on a database written with another signature and says which section changed).
// Section kinds know nothing of threads, ranks or SQLite; the engine knows nothing of physics.
//
// Rounds. Some kinds choose their cases from earlier results: the generations of an
// evolutionary algorithm, a chain of warm-started optimisations, wavefronts over a grid. They
// override RunRounds and call the engine once per round. Resume then needs nothing more: a
// round's ids already recorded are read back, not evaluated, so a deterministic driver replays
// the recorded rounds and continues where the run was killed.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace clutchopt::engine {

struct CaseRecord;

/// Evaluates the cases `ids` not yet recorded and returns the records of all `ids`, by id.
using RoundRunner = std::function<std::vector<CaseRecord>(const std::vector<std::int64_t>& ids)>;

/// What a section kind with many evaluations tells the engine.
class CaseSection {
 public:
  virtual ~CaseSection() = default;

  /// Column names of the inputs and outputs, with units, exactly as in the kind's CSV
  /// ("spring_preload_N", "peak_motor_torque_Nm"); they become columns of the cases table.
  virtual std::vector<std::string> InputColumns() const = 0;
  virtual std::vector<std::string> OutputColumns() const = 0;

  /// Number of cases; ids run 0 .. CaseCount() - 1.
  virtual std::int64_t CaseCount() const = 0;

  /// The inputs of case `id`, one per InputColumns() entry.
  virtual std::vector<double> CaseInputs(std::int64_t id) const = 0;

  /// Evaluates case `id` at `inputs`; one value per OutputColumns() entry. Throws on failure,
  /// and StopRequested when a stop signal cut a long evaluation short (the case is then not
  /// recorded).
  virtual std::vector<double> Evaluate(std::int64_t id, const std::vector<double>& inputs) const = 0;

  /// Everything that determines the cases (spec, resolved parameters), as text or a digest.
  virtual std::string Signature() const = 0;

  /// Runs the cases and returns the records the products are written from, ordered by id.
  /// Default: one round of every case 0 .. CaseCount() - 1.
  ///
  /// A kind whose cases depend on earlier results overrides this: it calls run_round(ids) as
  /// often as needed and changes what CaseInputs(id) returns between rounds (this runs on
  /// rank 0 only, and only here may the section change its state). Evaluate(id, inputs) must
  /// still depend on (id, inputs) alone: MPI worker ranks receive the inputs from rank 0 and
  /// never see the rounds. CaseCount() is then an upper bound on the ids used.
  virtual std::vector<CaseRecord> RunRounds(const RoundRunner& run_round);

  /// Whether CaseInputs(id) is the case's input for every id before any round runs (true for
  /// the default one round). A kind whose rounds set the inputs from earlier results returns
  /// false: --resume then compares a recorded case's inputs with CaseInputs(id) at its round,
  /// not before the first case.
  virtual bool InputsKnownBeforeRounds() const { return true; }
};

/// One finished case as recorded in the case database.
struct CaseRecord {
  std::int64_t id = 0;
  bool done = false;           ///< false: failed
  std::string error;           ///< the failure's message; empty when done
  double seconds = 0.0;        ///< wall time of the evaluation, s
  std::string worker;          ///< "thread 1", "rank 3", ...
  std::vector<double> inputs;  ///< as CaseInputs(id)
  std::vector<double> outputs; ///< as Evaluate(); empty when failed
  /// Evaluate() was cut short by a stop (it threw StopRequested): no result and no failure;
  /// the engine does not record it, so --resume evaluates the case again.
  bool stopped = false;
};

inline std::vector<CaseRecord> CaseSection::RunRounds(const RoundRunner& run_round) {
  std::vector<std::int64_t> ids(static_cast<std::size_t>(CaseCount()));
  for (std::size_t k = 0; k < ids.size(); ++k) ids[k] = static_cast<std::int64_t>(k);
  return run_round(ids);
}

}  // namespace clutchopt::engine
