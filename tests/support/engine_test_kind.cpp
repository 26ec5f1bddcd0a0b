#include "tests/support/engine_test_kind.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>
#include <thread>

#include "studies/io/json.hpp"
#include "studies/study_runner.hpp"
#include "studies/io/toml_fields.hpp"

namespace clutchopt::testing {
namespace {

struct EngineTestSpec {
  long long cases = 10;
  double scale = 1.0;
  std::set<long long> fail_ids;
  std::set<long long> nan_ids;
  double sleep_s = 0.0;
};

std::set<long long> ReadIds(const TomlContext& section, const std::string& key) {
  std::set<long long> ids;
  const toml::node* node = section.table.get(key);
  if (!node) return ids;
  const toml::array* array = node->as_array();
  if (!array) throw InputError(section.Where(node) + section.Field(key) + ": expected an array of case ids");
  for (const auto& element : *array) {
    const auto* value = element.as_integer();
    if (!value) throw InputError(section.Where(&element) + section.Field(key) + ": expected an integer case id");
    ids.insert(value->get());
  }
  return ids;
}

EngineTestSpec ReadSpec(const TomlContext& section) {
  section.CheckKeys({"name", "cases", "scale", "fail_ids", "nan_ids", "sleep_s"});
  EngineTestSpec spec;
  spec.cases = section.Integer("cases").value_or(10);
  if (spec.cases < 1)
    throw InputError(section.Where(section.table.get("cases")) + section.Field("cases") + ": " +
                     std::to_string(spec.cases) + " cases; allowed: 1 or more");
  spec.scale = section.Number("scale").value_or(1.0);
  spec.fail_ids = ReadIds(section, "fail_ids");
  spec.nan_ids = ReadIds(section, "nan_ids");
  spec.sleep_s = section.Number("sleep_s").value_or(0.0);
  return spec;
}

class EngineTestCases : public engine::CaseSection {
 public:
  explicit EngineTestCases(EngineTestSpec spec) : spec_(std::move(spec)) {}
  std::vector<std::string> InputColumns() const override { return {"x_m", "angle_rad"}; }
  std::vector<std::string> OutputColumns() const override { return {"force_N", "energy_J"}; }
  std::int64_t CaseCount() const override { return spec_.cases; }
  std::vector<double> CaseInputs(std::int64_t id) const override {
    return {0.001 * static_cast<double>(id), 0.1 * static_cast<double>(id)};
  }
  std::vector<double> Evaluate(std::int64_t id, const std::vector<double>& inputs) const override {
    if (spec_.sleep_s > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(spec_.sleep_s));
    if (spec_.fail_ids.count(id)) throw std::runtime_error("case " + std::to_string(id) + ": deliberately failed");
    const double x_m = inputs.at(0);
    const double angle_rad = inputs.at(1);
    const double energy_J = spec_.nan_ids.count(id) ? std::nan("") : spec_.scale * x_m * std::cos(angle_rad);
    return {spec_.scale * 1000.0 * x_m + std::sin(angle_rad), energy_J};
  }
  std::string Signature() const override {
    std::string text = "cases=" + std::to_string(spec_.cases) + "\n";
    char scale[64];
    std::snprintf(scale, sizeof scale, "scale=%.17g\n", spec_.scale);
    text += scale;
    text += "fail_ids=";
    for (long long id : spec_.fail_ids) text += std::to_string(id) + ",";
    text += "\nnan_ids=";
    for (long long id : spec_.nan_ids) text += std::to_string(id) + ",";
    return text + "\n";
  }

 private:
  EngineTestSpec spec_;
};

Json WriteProducts(const engine::RecordStream& records, const OutputDirectory& out, const std::string& folder) {
  std::string csv = "case_id,status,x_m,angle_rad,force_N,energy_J\n";
  records.ForEach([&](const engine::CaseRecord& record) {
    char line[256];
    if (record.done)
      std::snprintf(line, sizeof line, "%lld,done,%.17g,%.17g,%.17g,%.17g\n", static_cast<long long>(record.id),
                    record.inputs[0], record.inputs[1], record.outputs[0], record.outputs[1]);
    else
      std::snprintf(line, sizeof line, "%lld,failed,%.17g,%.17g,,\n", static_cast<long long>(record.id),
                    record.inputs[0], record.inputs[1]);
    csv += line;
  });
  out.Write(folder + "/cases.csv", csv);
  return {{"kind", "engine_test"}};
}

}  // namespace

void RegisterEngineTestKind() {
  RegisterStudySectionKind(
      "engine_test",
      ManyCaseKind<EngineTestSpec>{
          .read = [](const TomlContext& section, const ResolvedParameters&) { return ReadSpec(section); },
          .make_cases = [](const EngineTestSpec& spec, const ResolvedParameters&) -> std::unique_ptr<engine::CaseSection> {
            return std::make_unique<EngineTestCases>(spec);
          },
          .write_products = [](const EngineTestSpec&, const ResolvedParameters&, const std::vector<engine::CaseRecord>& records,
                               const OutputDirectory& out, const std::string& folder) {
            return WriteProducts(engine::RecordsInMemory(records), out, folder);
          },
          // The runner takes this one: the cases are recorded without being kept and read back
          // from cases.sqlite (CaseEngine::RecordAllCases), as for [[montecarlo]] and [[doe]], so
          // the kill -9, SIGTERM, --resume, --jobs and MPI tests run that path.
          .write_streamed_products = [](const EngineTestSpec&, const ResolvedParameters&, const engine::RecordStream& records,
                                        const OutputDirectory& out, const std::string& folder) {
            return WriteProducts(records, out, folder);
          }});
}

}  // namespace clutchopt::testing
