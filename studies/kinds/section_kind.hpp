// What a section kind of a study file is to the study runner (studies/study_runner.cpp): a
// check and either a runner (single-run kinds) or a maker of its engine::CaseSection and a
// writer of its products (many-case kinds). Each kind's file defines `XSectionKind()`
// returning one of these; the runner's table lists them by study-file key.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "studies/engine/case_section.hpp"
#include "studies/io/json_fwd.hpp"
#include "studies/io/output_directory.hpp"
#include "studies/io/parameter_file.hpp"

namespace clutchopt {

struct TomlContext;  // studies/io/toml_fields.hpp

/// Runs one section: reads `section`, computes, writes into out under `folder` + "/",
/// and returns its summary.
using StudySectionRunner = std::function<Json(const TomlContext& section, const ResolvedParameters& params,
                                                        const OutputDirectory& out, const std::string& folder)>;

/// Checks one section without computing or writing: reads and validates its spec and
/// whatever else is cheap that the runner would reject (e.g. a data file that cannot be
/// read). Throws InputError naming file, line and field.
using StudySectionCheck = std::function<void(const TomlContext& section, const ResolvedParameters& params)>;

/// Many-case kinds: reads the spec (throws InputError) and describes its cases. Called on
/// every MPI rank, so it must give the same CaseSection everywhere.
using CaseSectionMaker =
    std::function<std::unique_ptr<engine::CaseSection>(const TomlContext& section, const ResolvedParameters& params)>;

/// Many-case kinds: writes the products (CSV, summary, plots) into out under `folder` + "/"
/// from the records of every case, ordered by id; returns the section's summary.
using CaseProductsWriter = std::function<Json(const TomlContext& section, const ResolvedParameters& params,
                                              const std::vector<engine::CaseRecord>& records_by_id,
                                              const OutputDirectory& out, const std::string& folder)>;

/// One section kind of a study file: `check` and either `run` (single-run kinds) or
/// `make_cases` and `write_products` (many-case kinds).
struct StudySectionKind {
  StudySectionCheck check;
  StudySectionRunner run;
  CaseSectionMaker make_cases;
  CaseProductsWriter write_products;
};

}  // namespace clutchopt
