#include "studies/study_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>

#include "studies/fit_section.hpp"
#include "studies/parameter_json.hpp"
#include "studies/simulation_section.hpp"
#include "studies/optimize_section.hpp"
#include "studies/surface_output.hpp"
#include "studies/surface_section.hpp"
#include "studies/upshift_section.hpp"
#include "studies/version.hpp"

namespace clutchopt {
namespace {

// Per kind: `check` reads and validates the spec (and what else is cheap: data files);
// `run` reads it again (cheap) and computes.
void CheckSurfaceSection(const TomlContext& section, const ResolvedParameters&) { ReadSurfaceSpec(section); }

Json RunSurfaceSection(const TomlContext& section, const ResolvedParameters& params,
                                 const OutputDirectory& out, const std::string& folder) {
  const SurfaceSpec spec = ReadSurfaceSpec(section);
  SurfaceResult surface;
  try {
    surface = ComputeSurface(params.params, spec);
  } catch (const std::invalid_argument& error) {
    throw InputError(section.Where(nullptr) + section.path + ": " + error.what());
  }
  return WriteSurface(surface, params, out, folder + "/");
}

// A data file that cannot be read or parsed is named with the study line of `data`.
void CheckFitSection(const TomlContext& section, const ResolvedParameters&) {
  const FitSpec spec = ReadFitSpec(section);
  try {
    CheckFitData(spec);
  } catch (const InputError& error) {
    throw InputError(section.Where(section.table.get("data")) + section.Field("data") + ": " + error.what());
  }
}

Json RunFitSection(const TomlContext& section, const ResolvedParameters&, const OutputDirectory& out,
                   const std::string& folder) {
  return RunFit(ReadFitSpec(section), out, folder + "/");
}

void CheckSimulationSection(const TomlContext& section, const ResolvedParameters&) { ReadSimulationSpec(section); }

Json RunSimulationSection(const TomlContext& section, const ResolvedParameters& params, const OutputDirectory& out,
                          const std::string& folder) {
  return RunSimulation(ReadSimulationSpec(section), params, out, folder + "/");
}

void CheckUpshiftSection(const TomlContext& section, const ResolvedParameters&) { ReadUpshiftSpec(section); }

Json RunUpshiftSection(const TomlContext& section, const ResolvedParameters& params, const OutputDirectory& out,
                       const std::string& folder) {
  return RunUpshift(ReadUpshiftSpec(section), params, out, folder + "/");
}

void CheckOptimizeSection(const TomlContext& section, const ResolvedParameters&) { ReadOptimizeSpec(section); }

// Every section kind a study file may contain, by its array-of-tables key.
const std::map<std::string, StudySectionKind>& SectionRunners() {
  static const std::map<std::string, StudySectionKind> runners = {
      {"surface", {CheckSurfaceSection, RunSurfaceSection}},
      {"upshift", {CheckUpshiftSection, RunUpshiftSection}},
      {"simulation", {CheckSimulationSection, RunSimulationSection}},
      {"optimize", {CheckOptimizeSection, RunOptimizeSection}},
      {"fit", {CheckFitSection, RunFitSection}},
  };
  return runners;
}

// Reads the study and checks every section; with `run`, then runs them and returns the
// output folder (else returns "").
std::string CheckAndRunStudy(const StudyOptions& options, bool run) {
  const toml::table root = ParseTomlFile(options.study_file);
  const TomlContext top{root, options.study_file, ""};
  std::vector<const char*> allowed = {"name", "description", "parameters_file", "parameters"};
  for (const auto& [key, runner] : SectionRunners()) allowed.push_back(key.c_str());
  for (const auto& [key, node] : root) {
    bool known = false;
    for (const char* name : allowed) known = known || key.str() == name;
    if (!known) {
      std::string list;
      for (const char* name : allowed) list += (list.empty() ? "" : ", ") + std::string(name);
      throw InputError(top.Where(&node) + std::string(key.str()) + ": unknown key; expected one of: " + list);
    }
  }
  const std::string name = top.RequireString("name");
  CheckPlainFolderName(name, top.Where(root.get("name")) + "name");

  ParameterBuilder builder;
  const std::filesystem::path study_folder = std::filesystem::path(options.study_file).parent_path();
  if (const auto file = top.String("parameters_file")) builder.AddFile((study_folder / *file).string());
  if (const toml::table* table = top.Table("parameters")) builder.AddTable(*table, options.study_file);
  for (const auto& assignment : options.assignments) builder.AddAssignment(assignment);
  const ResolvedParameters params = builder.Resolve();

  // Collect the sections first so that every one is checked before anything runs.
  struct Section {
    std::string kind;
    TomlContext context;
    std::string folder;
  };
  std::vector<Section> sections;
  std::map<std::string, int> folders;
  for (const auto& [kind, runner] : SectionRunners()) {
    const toml::node* node = root.get(kind);
    if (!node) continue;
    const toml::array* array = node->as_array();
    if (!array) throw InputError(top.Where(node) + kind + ": expected [[" + kind + "]] tables");
    int index = 0;
    for (const auto& element : *array) {
      ++index;
      const toml::table* table = element.as_table();
      const std::string path = kind + "[" + std::to_string(index) + "]";
      if (!table) throw InputError(top.Where(&element) + path + ": expected a table");
      const TomlContext context{*table, options.study_file, path};
      const std::string folder = context.RequireString("name");
      if (folder.empty() || folder.find('/') != std::string::npos || folder.starts_with("."))
        throw InputError(context.Where(table->get("name")) + path + ".name: '" + folder + "' is not a plain folder name");
      if (folders[folder]++)
        throw InputError(context.Where(table->get("name")) + path + ".name: '" + folder + "' is used twice");
      sections.push_back({kind, context, folder});
    }
  }
  if (sections.empty()) throw InputError(options.study_file + ": the study has no sections to run");
  // In the order they stand in the file (the TOML root is keyed by kind, so sections were
  // collected kind by kind; TomlContext holds a reference, so sort an index).
  std::vector<std::size_t> order(sections.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return sections[a].context.table.source().begin.line < sections[b].context.table.source().begin.line;
  });
  std::vector<Section> in_file_order;
  for (std::size_t k : order) in_file_order.push_back(sections[k]);
  sections.swap(in_file_order);
  // Every section's spec is read and validated before the first one runs.
  for (const auto& section : sections) SectionRunners().at(section.kind).check(section.context, params);
  if (!run) return "";

  OutputDirectory out(options.out.empty() ? "results/" + name : options.out, "clutchopt study " + name);
  Json summary = {{"kind", "study"},
                            {"name", name},
                            {"description", top.String("description").value_or("")},
                            {"study_file", options.study_file},
                            {"clutchopt_version", kVersion},
                            {"parameters", ParametersToJson(params)},
                            {"sections", Json::array()}};
  int done = 0;
  for (const auto& section : sections) {
    const auto start = std::chrono::steady_clock::now();
    std::fprintf(stderr, "[%d/%zu] %s %s ...", ++done, sections.size(), section.kind.c_str(), section.folder.c_str());
    std::fflush(stderr);
    Json result = SectionRunners().at(section.kind).run(section.context, params, out, section.folder);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr, " done (%.2f s)\n", seconds);
    result.erase("parameters");  // stated once at the top
    result["folder"] = section.folder;
    result["wall_time_s"] = seconds;
    summary["sections"].push_back(result);
  }
  out.Write("summary.json", summary.dump(2) + "\n");
  out.Commit();
  return out.target().string();
}

}  // namespace

void CheckStudy(const StudyOptions& options) { CheckAndRunStudy(options, false); }

std::string RunStudy(const StudyOptions& options) { return CheckAndRunStudy(options, true); }

}  // namespace clutchopt
