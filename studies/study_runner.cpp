#include "studies/study_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "studies/engine/case_engine.hpp"
#include "studies/engine/cluster.hpp"
#include "studies/engine/study_database.hpp"
#include "studies/io/input_files.hpp"
#include "studies/io/report_page.hpp"
#include "studies/io/stop_request.hpp"
#include "studies/io/parameter_json.hpp"
#include "studies/io/status_lines.hpp"
#include "studies/io/text.hpp"
#include "studies/io/toml_fields.hpp"
#include "studies/io/toml_file.hpp"
#include "studies/io/version.hpp"
#include "studies/kinds/report_section.hpp"
#include "studies/section_kinds.hpp"

namespace clutchopt {
namespace {

// Every section kind a study file may contain, by its array-of-tables key.
std::map<std::string, StudySectionKind>& SectionRunners() {
  static std::map<std::string, StudySectionKind> runners = BuiltInSectionKinds();
  return runners;
}

std::string ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// What the engine records as a section's signature: the kind's own plus the columns and the
// case count, one "key=value" line each, so that a refused --resume can name the first
// differing line.
std::string EngineSignature(const std::string& kind, const engine::CaseSection& section) {
  std::string signature = "kind=" + kind + "\n";
  std::string list;
  for (const auto& column : section.InputColumns()) list += (list.empty() ? "" : ",") + column;
  signature += "input_columns=" + list + "\n";
  list.clear();
  for (const auto& column : section.OutputColumns()) list += (list.empty() ? "" : ",") + column;
  signature += "output_columns=" + list + "\n";
  signature += "case_count=" + std::to_string(section.CaseCount()) + "\n";
  return signature + section.Signature();
}

// The first line that differs between two signatures, "'old' -> 'new'", on one line.
// Sets each setting's key in every [[kind]] table of `root`, replacing the file's value. The
// inserted nodes carry no source line, which TomlContext::Where reports as the command line.
void ApplySectionSettings(const std::vector<SectionSetting>& settings, toml::table& root) {
  for (const SectionSetting& setting : settings) {
    toml::table parsed;
    try {
      parsed = toml::parse(setting.key + " = " + setting.toml_value);
    } catch (const toml::parse_error& error) {
      throw InputError("command line: " + setting.kind + "." + setting.key + " = " + setting.toml_value +
                       ": not a TOML value (" + std::string(error.description()) + ")");
    }
    RefuseNonDecimalIntegers(parsed, "", setting.kind);  // as a study file's would be
    toml::array* sections = root[setting.kind].as_array();
    if (!sections) continue;
    for (toml::node& element : *sections)
      if (toml::table* table = element.as_table())
        parsed.get(setting.key)->visit([&](const auto& value) { table->insert_or_assign(setting.key, value); });
  }
}

struct RunnerSection {
  std::string kind;
  TomlContext context;
  std::string folder;
  ReadSectionSpec spec;  ///< as the kind read it when the section was checked
};

// A [[report]] with a calibrated column: the sections its claims read, to be run a second
// time with the calibrated parameters before the report (into REPORT/calibrated/FOLDER/).
// Empty for any other section. Only single-run kinds can run again: a many-case section's
// cases live in the case database under its own folder, once. Each is checked with the
// calibrated parameters, so a section they make invalid fails before anything runs.
std::vector<const RunnerSection*> CalibratedSources(const RunnerSection& section, const std::vector<RunnerSection>& sections,
                                                    const ResolvedParameters& params, ResolvedParameters* calibrated) {
  if (section.kind != "report") return {};
  const ReportSpec spec = ReadReportSpec(section.context, params);
  if (!spec.calibrated) return {};
  const ResolvedParameters values = CalibratedParameters(spec, params);
  std::vector<const RunnerSection*> sources;
  for (const auto& folder : ReportSourceFolders(spec)) {
    const auto found = std::find_if(sections.begin(), sections.end(), [&](const RunnerSection& s) { return s.folder == folder; });
    if (found == sections.end()) throw InputError(spec.calibrated->where + ": no section '" + folder + "'");
    const StudySectionKind& kind = SectionRunners().at(found->kind);
    if (kind.many_cases())
      throw InputError(spec.calibrated->where + ": the claims read '" + folder + "', a [[" + found->kind +
                       "]] section of many cases, which cannot run a second time for the calibrated column; allowed: "
                       "single-run sections (quasi_static, simulation, surface, upshift, optimize, ...)");
    try {
      kind.Read(found->context, values);
    } catch (const InputError& error) {
      throw InputError(std::string(error.what()) + " (with the calibrated parameters of " + spec.calibrated->where + ")");
    }
    sources.push_back(&*found);
  }
  if (calibrated) *calibrated = values;
  return sources;
}

// Every section's estimated work, in file order: its kind's estimate, and for a [[report]]
// with a calibrated column also the sections it runs again with the calibrated parameters.
std::vector<StudySectionWork> SectionWorks(const std::vector<RunnerSection>& sections, const ResolvedParameters& params) {
  std::vector<StudySectionWork> works;
  for (const auto& section : sections) {
    SectionWork work = SectionRunners().at(section.kind).EstimateWork(section.context, section.spec);
    ResolvedParameters calibrated;
    for (const RunnerSection* source : CalibratedSources(section, sections, params, &calibrated)) {
      const SectionWork again = SectionRunners().at(source->kind).EstimateWork(source->context, source->spec);
      work.model_evaluations += again.model_evaluations;
      work.detail += "; again with the calibrated parameters: " + source->folder + " " + FormatWorkCount(again.model_evaluations);
    }
    works.push_back({section.kind, section.folder, work});
  }
  return works;
}

// The next power of ten at or above `work` and above `limit`: a limit that admits it (never
// below 1, the smallest limit).
std::string RaisedLimit(double work, double limit) {
  double raised = std::pow(10.0, std::ceil(std::log10(std::max(work, 1.0))));
  while (raised < work || raised <= limit) raised *= 10.0;
  char suggestion[32];
  std::snprintf(suggestion, sizeof suggestion, "%.0e", raised);
  return suggestion;
}

// The limit exactly as given (FormatWorkCount showed --max-work 1.5 as "2"), and an estimate
// rounded as everywhere else unless the rounding would hide that it is above the limit.
std::string LimitText(double limit) {
  return std::strtod(FormatWorkCount(limit).c_str(), nullptr) == limit ? FormatWorkCount(limit) : FormatNumber(limit);
}
std::string AboveLimitText(double work, double limit) {
  return std::strtod(FormatWorkCount(work).c_str(), nullptr) > limit ? FormatWorkCount(work) : FormatNumber(work);
}

// Where a section stands: "study.toml:12: doe[2] ('closed_loop')".
std::string SectionPlace(const RunnerSection& section) {
  return section.context.Where(nullptr) + section.context.path + " ('" + section.folder + "')";
}

// The estimated work of the whole study: the sum over its sections [model evaluations].
double StudyWork(const std::vector<StudySectionWork>& works) {
  double total = 0.0;
  for (const auto& work : works) total += work.work.model_evaluations;
  return total;
}

// Refuses the first section whose estimated work is above options.max_work, naming the file,
// the section, the estimate, the limit and the flag; then the study whose sections' sum is
// above it (2000 sections each below the limit asked for 2000 times it), naming the sum, its
// largest sections and the flag.
void CheckSectionWorks(const StudyOptions& options, const std::vector<RunnerSection>& sections,
                       const std::vector<StudySectionWork>& works) {
  if (!(std::isfinite(options.max_work) && options.max_work >= 1.0))
    throw InputError("--max-work: " + FormatNumber(options.max_work) +
                     " is not a limit; allowed: a finite number of model evaluations >= 1 (default " +
                     FormatWorkCount(kDefaultMaxWork) + ")");
  for (std::size_t k = 0; k < sections.size(); ++k) {
    const double work = works[k].work.model_evaluations;
    if (work <= options.max_work) continue;
    const std::string where = SectionPlace(sections[k]) + ": the estimated work is ";
    // No limit admits an estimate that is not finite.
    if (!std::isfinite(work))
      throw InputError(where + "not finite (" + works[k].work.detail + "), above any limit of --max-work " +
                       "(docs/reliability.md#bounded-work); nothing was run: reduce the section");
    throw InputError(where + AboveLimitText(work, options.max_work) + " model evaluations (" + works[k].work.detail +
                     "), above the limit of " + LimitText(options.max_work) +
                     " a section may ask for (docs/reliability.md#bounded-work); nothing was run: reduce the section, or "
                     "raise the limit explicitly, e.g. --max-work " + RaisedLimit(work, options.max_work));
  }
  const double total = StudyWork(works);
  if (total <= options.max_work) return;
  // The largest sections first (at most three named), in file order among equals.
  std::vector<std::size_t> order(sections.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return works[a].work.model_evaluations > works[b].work.model_evaluations; });
  std::string largest;
  for (std::size_t n = 0; n < std::min<std::size_t>(3, order.size()); ++n)
    largest += (n ? ", " : "") + SectionPlace(sections[order[n]]) + " " + FormatWorkCount(works[order[n]].work.model_evaluations);
  throw InputError(options.study_file + ": the estimated work of the study is " + AboveLimitText(total, options.max_work) +
                   " model evaluations, the sum over its " + std::to_string(sections.size()) +
                   " sections, each within the limit; above the limit of " + LimitText(options.max_work) +
                   " a study may ask for (docs/reliability.md#bounded-work); the largest: " + largest +
                   (sections.size() > 3 ? ", ..." : "") + "; nothing was run: reduce the sections, or raise the limit "
                   "explicitly, e.g. --max-work " + RaisedLimit(total, options.max_work));
}

// Reads the study and checks every section; with `run`, then runs them and returns the
// output folder (else returns an empty outcome). With `works`, returns every section's
// estimated work there instead of checking it (and does not run).
StudyOutcome CheckAndRunStudy(const StudyOptions& options, bool run, std::vector<StudySectionWork>* works = nullptr) {
  // Every file read from here on, directly or named in another, is kept out of the output
  // folder (OutputDirectory checks them; studies/io/input_files.hpp).
  const InputFileLog input_files;
  // --no-progress: no status line from the runner or a section kind, only warnings and errors.
  const StatusLinesScope status_lines(options.progress);
  RefuseEmptyPath(options.study_file, "STUDY (the study file)");
  toml::table root = ParseTomlFile(options.study_file);
  ApplySectionSettings(options.section_settings, root);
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
  if (const auto file = top.String("parameters_file")) {
    const std::string named = top.Where(root.get("parameters_file")) + "parameters_file";
    RefuseEmptyPath(*file, named);
    RecordInputFile((study_folder / *file).lexically_normal(), named);
    // A missing file, a folder or /dev/zero is named with the key that names it, as a
    // diaphragm_fit or design_from is; what the file holds is named by its own lines.
    try {
      CheckInputFile((study_folder / *file).string(), kMaxTomlFileBytes);
    } catch (const InputError& error) {
      throw InputError(named + ": " + error.what());
    }
    builder.AddFile((study_folder / *file).string());
  }
  if (const toml::table* table = top.Table("parameters")) builder.AddTable(TomlContext{*table, options.study_file, "parameters"});
  for (const auto& assignment : options.assignments) builder.AddAssignment(assignment);
  const ResolvedParameters params = builder.Resolve();

  // Collect the sections first so that every one is checked before anything runs.
  std::vector<RunnerSection> sections;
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
      CheckPlainFolderName(folder, context.Where(table->get("name")) + path + ".name");
      if (folders[folder]++)
        throw InputError(context.Where(table->get("name")) + path + ".name: '" + folder + "' is used twice");
      sections.push_back({kind, context, folder, {}});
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
  std::vector<RunnerSection> in_file_order;
  for (std::size_t k : order) in_file_order.push_back(sections[k]);
  sections.swap(in_file_order);
  // Every section's spec is read and validated before the first one runs.
  for (auto& section : sections) section.spec = SectionRunners().at(section.kind).Read(section.context, params);
  for (const auto& section : sections) CalibratedSources(section, sections, params, nullptr);
  // Every section's work is estimated and bounded before the first case of the study runs,
  // so a study whose third section is too big runs and writes nothing at all.
  const std::vector<StudySectionWork> section_works = SectionWorks(sections, params);
  if (works) {
    *works = section_works;
    return {};
  }
  CheckSectionWorks(options, sections, section_works);
  if (!run) return {};
  // Bounded: `--jobs 100000` on 60 000 cases aborted (a thread failed to start) after two
  // minutes and 2.3 GB.
  if (options.jobs < 0 || options.jobs > kMaxJobs)
    throw InputError("--jobs: " + std::to_string(options.jobs) + (options.jobs < 0 ? " is negative" : " threads is too many") +
                     "; allowed: 1 to " + std::to_string(kMaxJobs) + ", 0 for all cores");

  // Many-case sections: every rank builds the same CaseSections, indexed in file order.
  std::vector<std::unique_ptr<engine::CaseSection>> case_sections;
  std::vector<int> case_index(sections.size(), -1);
  for (std::size_t k = 0; k < sections.size(); ++k) {
    const StudySectionKind& kind = SectionRunners().at(sections[k].kind);
    if (!kind.many_cases()) continue;
    case_index[k] = static_cast<int>(case_sections.size());
    case_sections.push_back(kind.MakeCases(sections[k].spec, params));
  }
  engine::Cluster* cluster = options.cluster;
  if (cluster && cluster->rank() != 0) {  // an MPI worker: evaluate what rank 0 hands out
    std::vector<const engine::CaseSection*> pointers;
    for (const auto& section : case_sections) pointers.push_back(section.get());
    engine::ServeCases(*cluster, pointers);
    return {};
  }

  const std::string target = options.out.empty() ? "results/" + name : options.out;
  // The target is checked (clutchopt replaces only folders it created) before the case
  // database or anything else is created.
  // The files the sections name (parameters_file, diaphragm_fit, design_from, data) were
  // recorded while they were read above.
  OutputDirectory out(target, "clutchopt study " + name, {options.study_file});
  std::vector<engine::SectionInfo> infos(sections.size());
  std::unique_ptr<engine::StudyDatabase> database;
  if (!case_sections.empty()) {
    for (std::size_t k = 0; k < sections.size(); ++k) {
      if (case_index[k] < 0) continue;
      const engine::CaseSection& cases = *case_sections[static_cast<std::size_t>(case_index[k])];
      infos[k] = {sections[k].folder, sections[k].kind, static_cast<int>(k + 1), cases.CaseCount(),
                  EngineSignature(sections[k].kind, cases), cases.InputColumns(), cases.OutputColumns()};
    }
    const auto mode = options.resume == StudyResume::kResume    ? engine::ResumeMode::kResume
                      : options.resume == StudyResume::kRestart ? engine::ResumeMode::kRestart
                                                                : engine::ResumeMode::kFresh;
    database = std::make_unique<engine::StudyDatabase>(target, mode);
    // A recorded run continues only with the same cases: every recorded section must still be
    // in the study with the same signature (a description or a single-run section may change).
    const std::map<std::string, std::string> recorded = database->RecordedSignatures();
    for (const auto& [folder, signature] : recorded) {
      std::size_t k = 0;
      while (k < sections.size() && !(case_index[k] >= 0 && sections[k].folder == folder)) ++k;
      if (k == sections.size())
        throw InputError(options.study_file + ": --resume: section '" + folder +
                         "' of the recorded run is no longer in the study; undo the change or use --restart to "
                         "discard the recorded cases (" + database->recorded_file().string() + ")");
      if (signature != infos[k].signature)
        throw InputError(sections[k].context.Where(nullptr) + sections[k].context.path + " ('" + folder +
                         "'): --resume: its cases changed since the recorded run (" +
                         FirstDifference(signature, infos[k].signature) +
                         "); undo the change or use --restart to discard the recorded cases");
    }
    std::vector<engine::SectionInfo> case_infos;
    std::vector<const engine::CaseSection*> case_pointers;
    for (std::size_t k = 0; k < sections.size(); ++k)
      if (case_index[k] >= 0) {
        case_infos.push_back(infos[k]);
        case_pointers.push_back(case_sections[static_cast<std::size_t>(case_index[k])].get());
      }
    // A new run's database is created while the first cases run; a recorded one is written now.
    database->Prepare({options.study_file, ReadWholeFile(options.study_file), kVersion, ParametersToJson(params).dump()},
                      case_infos, case_pointers);
  }
  engine::CaseEngine case_engine(database ? &database->store() : nullptr, cluster,
                                 {options.jobs, 1.0, options.progress});
  // As many gnuplot processes at once as evaluation threads: a section's plots are drawn beside
  // each other and beside the sections that follow (their cases, their tables), and are all
  // waited for before a [[report]] (which checks its images) and before the study's summary.
  out.SetPlotParallelism(case_engine.threads());
  StudyOutcome outcome;

  Json summary = {{"kind", "study"},
                            {"name", name},
                            {"description", top.String("description").value_or("")},
                            {"study_file", options.study_file},
                            {"clutchopt_version", kVersion},
                            {"parameters", ParametersToJson(params)},
                            {"sections", Json::array()}};
  if (!options.section_settings.empty()) {
    Json settings = Json::array();
    for (const auto& setting : options.section_settings)
      settings.push_back(setting.kind + "." + setting.key + " = " + setting.toml_value);
    summary["command_line_settings"] = settings;
  }
  // Before the first case: what each section was estimated to ask for (bounded above).
  for (const auto& work : section_works)
    StatusLine("clutchopt: estimated work: %s %s: %s model evaluations (%s)\n", work.kind.c_str(), work.folder.c_str(),
               FormatWorkCount(work.work.model_evaluations).c_str(), MessageText(work.work.detail).c_str());
  // The study's total, bounded by the same limit (one section: its line is the total).
  if (section_works.size() > 1)
    StatusLine("clutchopt: estimated work: study %s: %s model evaluations in %zu sections (limit %s, --max-work)\n", name.c_str(),
               FormatWorkCount(StudyWork(section_works)).c_str(), section_works.size(), LimitText(options.max_work).c_str());
  int done = 0;
  for (const auto& section : sections) {
    const auto start = std::chrono::steady_clock::now();
    const std::size_t k = static_cast<std::size_t>(&section - sections.data());
    // Between sections (a study of many [[fit]] or other single-run sections): the message
    // ends with what the run keeps (OutputDirectory's stop context).
    if (StopSignal() != 0)
      ThrowIfStopRequested("before section '" + section.folder + "' (" + std::to_string(k) + " of " +
                           std::to_string(sections.size()) + " sections done)");
    const StudySectionKind& kind = SectionRunners().at(section.kind);
    Json result;
    if (case_index[k] >= 0) {
      StatusLine("[%d/%zu] %s %s: %lld cases on %d thread(s)%s\n", ++done, sections.size(), section.kind.c_str(),
                 section.folder.c_str(), static_cast<long long>(infos[k].case_count), case_engine.threads(),
                 cluster && cluster->distributed() ? (" and " + std::to_string(cluster->size() - 1) + " worker rank(s)").c_str() : "");
      const std::int64_t evaluated_before = case_engine.evaluated();
      engine::CaseSection& cases = *case_sections[static_cast<std::size_t>(case_index[k])];
      // A kind that streams its products: the records go to the database as they finish and
      // are read back from it pass by pass (memory flat in the number of cases); any other
      // kind gets them all, in memory, from its rounds.
      std::vector<engine::CaseRecord> records;
      engine::SectionCounts counts;
      if (kind.streams_products()) {
        counts = case_engine.RecordAllCases(infos[k], case_index[k], cases);
      } else {
        try {
          records = cases.RunRounds(
              [&](const std::vector<std::int64_t>& ids) { return case_engine.RunCases(infos[k], case_index[k], cases, ids); });
        } catch (const engine::RecordedInputChanged& changed) {  // a kind whose rounds set its inputs
          throw database->Refusal(changed.row());
        }
        case_engine.FinishSection(infos[k]);
        counts.cases = static_cast<std::int64_t>(records.size());
        for (const auto& record : records) counts.failed += record.done ? 0 : 1;
      }
      const std::int64_t failed = counts.failed;
      // No case done: gnuplot refuses empty data. The tables are written; every plot is a note.
      const bool none_done = failed == counts.cases;
      if (none_done)
        out.SkipPlots("no case of section '" + section.folder + "' is done (all " + std::to_string(failed) +
                      " failed; their errors are in the study's cases.sqlite)");
      if (kind.streams_products())
        result = kind.WriteStreamedProducts(section.spec, params, engine::StoredRecords(database->store(), infos[k].section),
                                            out, section.folder);
      else
        result = kind.WriteProducts(section.spec, params, records, out, section.folder);
      if (none_done) {
        out.SkipPlots("");
        result["plots_not_drawn"] = {{"reason", "no case is done"}, {"notes", out.TakePlotNotes()}};
        outcome.plots_not_drawn.push_back(section.folder);
      }
      result["cases"] = counts.cases;
      result["failed_cases"] = failed;
      result["evaluated_cases"] = case_engine.evaluated() - evaluated_before;
      outcome.cases += counts.cases;
      outcome.failed_cases += failed;
    } else {
      if (section.kind == "report") out.FinishPlots();  // its claims' images must be drawn
      StatusLine("[%d/%zu] %s %s ...", ++done, sections.size(), section.kind.c_str(), section.folder.c_str());
      ResolvedParameters calibrated;
      const std::vector<const RunnerSection*> again = CalibratedSources(section, sections, params, &calibrated);
      if (!again.empty()) StatusLine(" %zu section(s) again with the calibrated parameters ...", again.size());
      try {
        for (const RunnerSection* source : again)
          SectionRunners().at(source->kind).Run(source->context, calibrated, out,
                                                section.folder + "/" + kCalibratedSubfolder + "/" + source->folder);
        result = kind.Run(section.context, params, out, section.folder);
      } catch (...) {
        StatusLine("\n");  // the message that follows starts its own line, after "[k/n] KIND NAME ..."
        throw;
      }
    }
    // A section that lists its own unmet requirements has said why; the generic reasons
    // (an infeasible optimum, an unconverged fit) are for the kinds that do not.
    const std::size_t listed_before = outcome.requirements_not_met.size();
    if (const auto it = result.find("requirements_not_met"); it != result.end() && it->is_array())
      for (const auto& why : *it) outcome.requirements_not_met.push_back(section.folder + ": " + why.get<std::string>());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (case_index[k] < 0) StatusLine(" done (%.2f s)\n", seconds);
    result.erase("parameters");  // stated once at the top
    if (const std::string why = UnsuccessfulSectionReason(result);
        !why.empty() && outcome.requirements_not_met.size() == listed_before)
      outcome.requirements_not_met.push_back(section.folder + ": " + why);
    result["folder"] = section.folder;
    result["wall_time_s"] = seconds;
    summary["sections"].push_back(result);
  }
  if (!outcome.requirements_not_met.empty()) summary["requirements_not_met"] = outcome.requirements_not_met;
  if (database) {
    summary["cases"] = outcome.cases;
    summary["failed_cases"] = outcome.failed_cases;
    summary["case_database"] = "cases.sqlite";
  }
  out.FinishPlots();  // every plot drawn (or its failure thrown) before the study's summary and page
  out.Write("summary.json", summary.dump(2) + "\n");
  if (database) database->PlaceInto(out.staging());
  if (options.html) out.Write("index.html", ReportPageHtml(out.staging()));  // from the files above, committed with them
  out.Commit();
  if (database) database->RemoveWorkFolder();
  outcome.folder = out.target().string();
  outcome.evaluated_cases = case_engine.evaluated();
  return outcome;
}

}  // namespace

std::string UnsuccessfulSectionReason(const Json& section_summary) {
  if (!section_summary.is_object()) return "";
  const auto feasible = section_summary.find("feasible");
  if (feasible != section_summary.end() && feasible->is_boolean() && !feasible->get<bool>())
    return "the optimum is INFEASIBLE (see most_violated in its summary.json)";
  const auto kind = section_summary.find("kind");
  const auto status = section_summary.find("status");
  if (kind != section_summary.end() && *kind == "fit" && status != section_summary.end() && status->is_string() &&
      *status != "converged")
    return "the fit's status is '" + status->get<std::string>() + "' (see solver_report in its summary.json)";
  return "";
}

void RegisterStudySectionKind(const std::string& key, StudySectionKind kind) {
  SectionRunners().insert_or_assign(key, std::move(kind));
}

void CheckStudy(const StudyOptions& options) { CheckAndRunStudy(options, false); }

std::vector<StudySectionWork> EstimateStudyWork(const StudyOptions& options) {
  std::vector<StudySectionWork> works;
  CheckAndRunStudy(options, false, &works);
  return works;
}

std::string RunStudy(const StudyOptions& options) { return CheckAndRunStudy(options, true).folder; }

StudyOutcome RunStudyWithOutcome(const StudyOptions& options) { return CheckAndRunStudy(options, true); }

}  // namespace clutchopt
