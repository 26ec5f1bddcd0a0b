#include "studies/kinds/section_kind.hpp"

#include <stdexcept>

#include "studies/io/json.hpp"

namespace clutchopt {

StudySectionKind::StudySectionKind(SingleRunKind kind)
    : read_([check = std::move(kind.check)](const TomlContext& section, const ResolvedParameters& params) {
        check(section, params);
        return ReadSectionSpec();
      }),
      run_(std::move(kind.run)),
      keys_(std::move(kind.keys)) {
  if (kind.estimate)
    estimate_ = [estimate = std::move(kind.estimate)](const TomlContext& section, const ReadSectionSpec&) { return estimate(section); };
}

SectionWork StudySectionKind::EstimateWork(const TomlContext& section, const ReadSectionSpec& spec) const {
  if (!estimate_) return {0.0, "not estimated"};
  return estimate_(section, spec);
}

ReadSectionSpec StudySectionKind::Read(const TomlContext& section, const ResolvedParameters& params) const {
  return read_(section, params);
}

Json StudySectionKind::Run(const TomlContext& section, const ResolvedParameters& params, const OutputDirectory& out,
                           const std::string& folder) const {
  if (!run_) throw std::logic_error("StudySectionKind::Run: a many-case kind");
  return run_(section, params, out, folder);
}

std::unique_ptr<engine::CaseSection> StudySectionKind::MakeCases(const ReadSectionSpec& spec,
                                                                const ResolvedParameters& params) const {
  if (!make_cases_) throw std::logic_error("StudySectionKind::MakeCases: a single-run kind");
  return make_cases_(spec, params);
}

Json StudySectionKind::WriteProducts(const ReadSectionSpec& spec, const ResolvedParameters& params,
                                     const std::vector<engine::CaseRecord>& records_by_id, const OutputDirectory& out,
                                     const std::string& folder) const {
  if (!write_products_) throw std::logic_error("StudySectionKind::WriteProducts: a single-run kind");
  return write_products_(spec, params, records_by_id, out, folder);
}

Json StudySectionKind::WriteStreamedProducts(const ReadSectionSpec& spec, const ResolvedParameters& params,
                                             const engine::RecordStream& records, const OutputDirectory& out,
                                             const std::string& folder) const {
  if (!write_streamed_products_) throw std::logic_error("StudySectionKind::WriteStreamedProducts: the kind does not stream");
  return write_streamed_products_(spec, params, records, out, folder);
}

}  // namespace clutchopt
