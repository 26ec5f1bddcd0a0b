// The contract between a section kind that has many evaluations and the study engine.
//
// A case is (section, case id, inputs) -> outputs or a failure. A section kind describes its
// cases through CaseSection; the engine (studies/engine/) evaluates them on threads or MPI
// ranks, records them in the case database (cases.sqlite) and hands the finished records back,
// ordered by case id, so that the kind writes its products (CSV, plots, summary) from them.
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
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace clutchopt::engine {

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

  /// Evaluates case `id` at `inputs`; one value per OutputColumns() entry. Throws on failure.
  virtual std::vector<double> Evaluate(std::int64_t id, const std::vector<double>& inputs) const = 0;

  /// Everything that determines the cases (spec, resolved parameters), as text or a digest.
  virtual std::string Signature() const = 0;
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
};

}  // namespace clutchopt::engine
