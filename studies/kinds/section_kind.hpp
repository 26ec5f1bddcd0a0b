// What a section kind of a study file is to the study runner (studies/study_runner.cpp).
// Each kind's file defines `NAMESectionKind()` returning one, built from one of two
// descriptions whose steps are named:
//
//   StudySectionKind SurfaceSectionKind() {          // a single-run kind
//     return SingleRunKind{.check = CheckSurfaceSection, .run = RunSurfaceSection,
//                          .estimate = EstimateOfSpec<ReadSurfaceSpec, EstimateSurfaceWork>};
//   }
//   StudySectionKind DoeSectionKind() {              // a many-case kind
//     return ManyCaseKind<DoeSpec>{.read = ReadDoeSpec, .make_cases = MakeDoeCases,
//                                  .write_products = WriteDoeProducts, .keys = DoeKeyRows,
//                                  .estimate = EstimateDoeWork};
//   }
//
// The runner's table (studies/section_kinds.cpp) lists them by study-file key. A many-case
// kind's spec is read once, when the runner checks every section before the first runs, and
// the runner hands that spec to make_cases, write_products and estimate. Every kind's
// `estimate` gives the work its section asks for (studies/kinds/section_work.hpp), which the
// runner bounds before the first case of the study.
#pragma once

#include <any>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "studies/engine/case_section.hpp"
#include "studies/engine/record_stream.hpp"
#include "studies/io/json_fwd.hpp"
#include "studies/io/key_table.hpp"
#include "studies/io/output_directory.hpp"
#include "studies/io/parameter_file.hpp"
#include "studies/kinds/section_work.hpp"

namespace clutchopt {

struct TomlContext;  // studies/io/toml_fields.hpp

/// The rows of a kind's key table in the docs (studies/io/key_table.hpp), from its field
/// lists; empty for a kind whose keys are not declared in field lists yet.
using SectionKeyRows = std::function<std::vector<KeyRow>()>;

/// A kind whose section runs once: `check` reads and validates the spec, and whatever else is
/// cheap that `run` would reject (e.g. a data file that cannot be read), without computing
/// or writing; throws InputError naming file, line and field. `run` reads `section`,
/// computes, writes into out under `folder` + "/" and returns its summary. `estimate` (both
/// kinds): the work of a checked section (section_work.hpp), without computing it.
struct SingleRunKind {
  std::function<void(const TomlContext& section, const ResolvedParameters& params)> check;
  std::function<Json(const TomlContext& section, const ResolvedParameters& params, const OutputDirectory& out,
                     const std::string& folder)>
      run;
  SectionKeyRows keys = {};
  std::function<SectionWork(const TomlContext& section)> estimate = {};
};

/// A single-run kind's `estimate` from its spec reader and the spec's estimate:
/// `.estimate = EstimateOfSpec<ReadFitSpec, EstimateFitWork>`.
template <auto read_spec, auto estimate_work>
SectionWork EstimateOfSpec(const TomlContext& section) {
  return estimate_work(read_spec(section));
}

/// A kind whose section is many cases on the study engine (studies/engine/): `read` reads and
/// validates the spec (throws InputError naming file, line and field); `make_cases`
/// describes its cases (called on every MPI rank, so it must give the same CaseSection
/// everywhere); `write_products` writes CSV, summary and plots into out under `folder` + "/"
/// from the records of every case, ordered by id, and returns the section's summary. `keys`
/// (both kinds): the key table of the docs. `write_streamed_products` (optional, for a kind
/// of one round whose sections may have 10^6 cases): the same products from the records
/// streamed out of the case database pass by pass (engine::RecordStream), so that they are
/// never all in memory; when given, the runner records the cases without keeping them
/// (CaseEngine::RecordAllCases, not RunRounds) and calls it instead of `write_products`.
template <class Spec>
struct ManyCaseKind {
  std::function<Spec(const TomlContext& section, const ResolvedParameters& params)> read;
  std::function<std::unique_ptr<engine::CaseSection>(const Spec& spec, const ResolvedParameters& params)> make_cases;
  std::function<Json(const Spec& spec, const ResolvedParameters& params, const std::vector<engine::CaseRecord>& records_by_id,
                     const OutputDirectory& out, const std::string& folder)>
      write_products;
  SectionKeyRows keys = {};
  std::function<Json(const Spec& spec, const ResolvedParameters& params, const engine::RecordStream& records,
                     const OutputDirectory& out, const std::string& folder)>
      write_streamed_products = {};
  std::function<SectionWork(const Spec& spec)> estimate = {};
};

/// A section's spec as its kind read it (a many-case kind's Spec; empty for a single-run
/// kind), kept by the runner from the check to the products.
using ReadSectionSpec = std::any;

/// One section kind, as the runner calls it.
class StudySectionKind {
 public:
  StudySectionKind(SingleRunKind kind);  // implicit: a kind returns its description

  template <class Spec>
  StudySectionKind(ManyCaseKind<Spec> kind)  // implicit, as above
      : read_([read = std::move(kind.read)](const TomlContext& section, const ResolvedParameters& params) {
          return ReadSectionSpec(std::make_shared<const Spec>(read(section, params)));
        }),
        make_cases_([make_cases = std::move(kind.make_cases)](const ReadSectionSpec& spec, const ResolvedParameters& params) {
          return make_cases(*std::any_cast<const std::shared_ptr<const Spec>&>(spec), params);
        }),
        write_products_([write = std::move(kind.write_products)](
                            const ReadSectionSpec& spec, const ResolvedParameters& params,
                            const std::vector<engine::CaseRecord>& records_by_id, const OutputDirectory& out,
                            const std::string& folder) {
          return write(*std::any_cast<const std::shared_ptr<const Spec>&>(spec), params, records_by_id, out, folder);
        }),
        keys_(std::move(kind.keys)) {
    if (kind.write_streamed_products)
      write_streamed_products_ = [write = std::move(kind.write_streamed_products)](
                                     const ReadSectionSpec& spec, const ResolvedParameters& params,
                                     const engine::RecordStream& records, const OutputDirectory& out, const std::string& folder) {
        return write(*std::any_cast<const std::shared_ptr<const Spec>&>(spec), params, records, out, folder);
      };
    if (kind.estimate)
      estimate_ = [estimate = std::move(kind.estimate)](const TomlContext&, const ReadSectionSpec& spec) {
        return estimate(*std::any_cast<const std::shared_ptr<const Spec>&>(spec));
      };
  }

  /// The rows of the kind's key table in the docs (none when its keys are not declared).
  std::vector<KeyRow> Keys() const { return keys_ ? keys_() : std::vector<KeyRow>(); }

  /// Whether the section is many cases (make_cases, write_products) rather than one run.
  bool many_cases() const { return static_cast<bool>(make_cases_); }

  /// Reads and checks one section without computing or writing; throws InputError naming
  /// file, line and field. Returns the spec a many-case kind's later steps take.
  ReadSectionSpec Read(const TomlContext& section, const ResolvedParameters& params) const;

  /// Whether the kind estimates its work (every built-in kind does).
  bool estimates_work() const { return static_cast<bool>(estimate_); }

  /// The work of a section that Read checked (its spec as Read returned it), which depends on
  /// the spec alone; a kind without an estimate gives 0 model evaluations, "not estimated".
  SectionWork EstimateWork(const TomlContext& section, const ReadSectionSpec& spec) const;

  /// Single-run kinds: runs the section (see SingleRunKind::run).
  Json Run(const TomlContext& section, const ResolvedParameters& params, const OutputDirectory& out,
           const std::string& folder) const;

  /// Many-case kinds: the cases of a section whose spec Read returned.
  std::unique_ptr<engine::CaseSection> MakeCases(const ReadSectionSpec& spec, const ResolvedParameters& params) const;

  /// Many-case kinds: the products of a section from its records, ordered by id.
  Json WriteProducts(const ReadSectionSpec& spec, const ResolvedParameters& params,
                     const std::vector<engine::CaseRecord>& records_by_id, const OutputDirectory& out,
                     const std::string& folder) const;

  /// Whether the kind writes its products from streamed records (WriteStreamedProducts).
  bool streams_products() const { return static_cast<bool>(write_streamed_products_); }
  /// Many-case kinds that stream: the products from records visited pass by pass.
  Json WriteStreamedProducts(const ReadSectionSpec& spec, const ResolvedParameters& params,
                             const engine::RecordStream& records, const OutputDirectory& out, const std::string& folder) const;

 private:
  std::function<ReadSectionSpec(const TomlContext&, const ResolvedParameters&)> read_;
  std::function<Json(const TomlContext&, const ResolvedParameters&, const OutputDirectory&, const std::string&)> run_;
  std::function<std::unique_ptr<engine::CaseSection>(const ReadSectionSpec&, const ResolvedParameters&)> make_cases_;
  std::function<Json(const ReadSectionSpec&, const ResolvedParameters&, const std::vector<engine::CaseRecord>&,
                     const OutputDirectory&, const std::string&)>
      write_products_;
  std::function<Json(const ReadSectionSpec&, const ResolvedParameters&, const engine::RecordStream&, const OutputDirectory&,
                     const std::string&)>
      write_streamed_products_;
  SectionKeyRows keys_;
  std::function<SectionWork(const TomlContext&, const ReadSectionSpec&)> estimate_;
};

}  // namespace clutchopt
