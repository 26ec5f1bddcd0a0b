#include "studies/kinds/report_section.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "studies/io/design_point.hpp"
#include "studies/io/json.hpp"
#include "studies/io/key_table.hpp"
#include "studies/io/parameter_file.hpp"
#include "studies/io/setting_fields.hpp"
#include "studies/io/text.hpp"
#include "studies/io/toml_file.hpp"
#include "studies/io/version.hpp"

namespace clutchopt {
namespace {

// "FOLDER#/pointer" -> {FOLDER, /pointer}; throws InputError at `where` otherwise.
std::pair<std::string, std::string> SplitSource(const std::string& source, const std::string& where) {
  const auto hash = source.find('#');
  if (hash == std::string::npos || hash == 0 || hash + 1 >= source.size() || source[hash + 1] != '/')
    throw InputError(where + ": '" + source + "' is not FOLDER#/json/pointer (e.g. \"fig14_step_upward#/variants/0/final/normal_force_N\")");
  const std::string pointer = source.substr(hash + 1);
  try {
    (void)Json::json_pointer(pointer);
  } catch (const nlohmann::json::exception& error) {
    throw InputError(where + ": '" + pointer + "' is not a JSON pointer (" + error.what() + ")");
  }
  return {source.substr(0, hash), pointer};
}

// The names of the sections standing before `line` in the study file, of any kind; throws
// when the study has more than one [[report]] (each writes REPORT.md at the root).
std::vector<std::string> SectionFoldersBefore(const std::string& study_file, long line, const std::string& where) {
  std::vector<std::string> folders;
  const toml::table root = ParseTomlFile(study_file);
  if (const toml::array* reports = root["report"].as_array(); reports && reports->size() > 1)
    throw InputError(where + ": the study has " + std::to_string(reports->size()) +
                     " [[report]] sections; allowed: one (it writes REPORT.md at the study's root)");
  for (const auto& [key, node] : root) {
    const toml::array* array = node.as_array();
    if (!array) continue;
    for (const auto& element : *array) {
      const toml::table* table = element.as_table();
      if (!table || static_cast<long>(table->source().begin.line) >= line) continue;
      if (const auto name = table->get_as<std::string>("name")) folders.push_back(name->get());
    }
  }
  return folders;
}

// Study text on one line of REPORT.md (a heading, a list item, a bold sentence): each line
// break (LF, CR LF, CR) a space; a line break would end the heading or the item and leave
// the rest as a paragraph of its own.
std::string InlineText(const std::string& text) {
  std::string line;
  for (std::size_t k = 0; k < text.size(); ++k) {
    if (text[k] == '\r' && k + 1 < text.size() && text[k + 1] == '\n') continue;  // CR LF: one space
    line += (text[k] == '\n' || text[k] == '\r') ? ' ' : text[k];
  }
  return line;
}

// Study text as one cell of a Markdown table: on one line (InlineText), each '|' escaped as
// '\|' (either would end the cell or the row and break the table) and each '\' as '\\' (a
// backslash of the text before a '|' would otherwise escape the escape). Every text that reaches
// a table cell goes through it: claims, paper text, units (in the numbers), sources, labels.
std::string TableCell(const std::string& text) {
  std::string cell;
  for (const char c : InlineText(text)) {
    if (c == '|' || c == '\\') cell += '\\';  // \| and \\: a backslash of the text must not escape the bar
    cell += c;
  }
  return cell;
}

// A number for the report's tables: 4 significant digits, a percentage for dimensionless
// changes and ratios, the unit otherwise.
std::string Shown(double value, const std::string& unit, ClaimComparison comparison) {
  char buffer[64];
  if (unit == "1" && comparison == ClaimComparison::change) {
    std::snprintf(buffer, sizeof buffer, "%+.1f %%", 100.0 * value);
    return buffer;
  }
  std::snprintf(buffer, sizeof buffer, "%.4g", value);
  return unit == "1" ? std::string(buffer) : std::string(buffer) + " " + unit;
}

double NumberAt(const Json& summaries, const std::string& source, const ReportClaim& claim) {
  const auto [folder, pointer] = SplitSource(source, claim.where);
  if (!summaries.contains(folder))
    throw InputError(claim.where + ": section '" + folder + "' wrote no summary.json");
  const Json& summary = summaries.at(folder);
  const Json::json_pointer at(pointer);
  if (!summary.contains(at))
    throw InputError(claim.where + ": " + folder + "/summary.json has nothing at " + pointer);
  const Json& value = summary.at(at);
  if (!value.is_number() || !std::isfinite(value.get<double>()))
    throw InputError(claim.where + ": " + folder + "/summary.json" + pointer + " is " + value.dump() +
                     ", not a finite number");
  return value.get<double>();
}

constexpr const char* kClaimComparisonNames[] = {"value", "ratio", "change"};  // ClaimComparison's order

// The keys of a [[report]] section, declared once (studies/io/setting_fields.hpp); the
// title defaults to the name. The claims and the calibrated column are read by the section
// (their keys: the lists below). Rules between keys: at least one claim, the claims' and
// the calibrated column's below.
constexpr auto kReportFields = [](ReportSpec& spec, auto&& visit) {
  visit(spec.name, SettingInfo{.key = "name", .presence = Presence::required, .description = "the section's folder (claims.csv, summary.json)"});
  visit(spec.title, SettingInfo{.key = "title", .description = "REPORT.md's title; default the name"});
  visit(spec.introduction, SettingInfo{.key = "introduction", .description = "a Markdown paragraph under the title"});
  ReadBySection by_section;
  visit(by_section, BySectionSetting("claim", "array of tables", "the claims, at least one (`claim[].` below)",
                                     Presence::required));
  visit(by_section, BySectionSetting("calibrated", "table",
                                     "a second model column with other parameters (`calibrated.` below)"));
};

// The text keys of a [[report.claim]], read before its numbers (their unit is `unit`).
// Rules between keys after the reading: model and versus name sections before the report
// (FOLDER#/json/pointer), versus exactly with as = "ratio" or "change".
constexpr auto kClaimTextFields = [](ReportClaim& claim, auto&& visit) {
  visit(claim.group, SettingInfo{.key = "group", .presence = Presence::required, .description = "claims of one group share a table and its images"});
  visit(claim.claim, SettingInfo{.key = "claim", .presence = Presence::required, .description = "what the paper states"});
  visit(claim.paper_text, SettingInfo{.key = "paper_text", .description = "the paper's own words, shown beside the number"});
  visit(claim.unit, SettingInfo{.key = "unit", .presence = Presence::required,
                                .description = "the unit of paper, the model's value and agree_within; \"1\" for none"});
  visit(claim.model, SettingInfo{.key = "model", .presence = Presence::required,
                                 .description = "FOLDER#/json/pointer: a number in the summary.json of a section before the report"});
  visit(claim.versus, SettingInfo{.key = "versus", .description = "the same, the reference of as = \"ratio\" or \"change\""});
  visit(claim.comparison, SettingInfo{.key = "as", .values = kClaimComparisonNames,
                                      .description = "the model's value, model / versus, or model / versus - 1"});
  visit(claim.why, SettingInfo{.key = "why", .description = "the reason where model and paper differ (shown when they do)"});
  ReadBySection images;
  visit(images, BySectionSetting("images", "array of strings",
                                 "image files inside this study's output, written by it"));
};

// The numeric settings of a [[report.claim]] (studies/io/setting_fields.hpp); the defaults are
// ReportClaim's member initialisers. paper and agree_within are in the claim's `unit` (read
// first; "1" shows none), which may be any unit, so their ranges bound the magnitude only:
// 1e12 of a unit is beyond any figure the paper prints. scale converts SI to `unit` (1000
// for s -> ms, 1e-3 for Pa -> kPa), so |scale| <= 1e12 too. Cross-field rules after the
// reading: scale non-zero, exactly one of agree_within and agree_within_percent.
constexpr auto kClaimFields = [](ReportClaim& claim, auto&& visit) {
  const char* unit = claim.unit == "1" ? "" : claim.unit.c_str();
  visit(claim.paper, SettingInfo{.key = "paper", .unit = unit, .lower = -1e12, .upper = 1e12, .presence = Presence::required,
                                 .description = "the paper's number (in unit)"});
  visit(claim.scale, SettingInfo{.key = "scale", .lower = -1e12, .upper = 1e12,
                                 .description = "non-zero: the model's SI value x scale is in unit"});
  visit(claim.agree_within, SettingInfo{.key = "agree_within", .unit = unit, .lower = 0.0, .upper = 1e12,
                                        .description = "|model - paper| allowed, in unit; or agree_within_percent"});
  visit(claim.agree_within_percent, SettingInfo{.key = "agree_within_percent", .unit = "%", .lower = 0.0, .upper = 100.0,
                                                .description = "|model - paper| allowed, % of |paper|; or agree_within"});
};

// The keys of the calibrated column; its label defaults to "calibrated". Its design_from is
// read by ReadDesignPoint (studies/io/design_point.hpp).
constexpr auto kCalibratedFields = [](ReportCalibrated& calibrated, auto&& visit) {
  visit(calibrated.label, SettingInfo{.key = "label", .description = "the column's heading"});
  ReadBySection design_from;
  visit(design_from, BySectionSetting("design_from", "table `{ summary, section }`",
                                      "an optimisation's summary.json (relative to the study file) whose optimum sets the parameters",
                                      Presence::required));
};

ReportCalibrated CalibratedDefaults() {
  ReportCalibrated calibrated;
  calibrated.label = "calibrated";
  return calibrated;
}

// "motor.back_emf_constant = 0.05184 V*s/rad, motor.torque_constant = 0.08 N*m/A": the
// calibrated column's values with their units, for the report's text.
std::string CalibratedValuesText(const ReportCalibrated& calibrated) {
  std::string text;
  for (const auto& [name, value] : calibrated.design.values) {
    ActuatorParams<double> copy = calibrated.design.params;
    FieldInfo info{};
    FindField(copy, name, &info);
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.4g", value);
    const std::string unit = info.unit && std::string(info.unit) != "1" ? std::string(" ") + info.unit : std::string();
    text += (text.empty() ? "" : ", ") + name + " = " + buffer + unit;
  }
  return text;
}

// The summaries of the sections the claims read: folder -> summary.json, from
// `subfolder` + FOLDER + "/summary.json" of the staging folder.
Json ReadSourceSummaries(const ReportSpec& spec, const OutputDirectory& out, const std::string& subfolder) {
  Json summaries = Json::object();
  for (const auto& claim : spec.claims)
    for (const std::string* source : {&claim.model, &claim.versus}) {
      if (source->empty()) continue;
      const std::string name = SplitSource(*source, claim.where).first;
      if (summaries.contains(name)) continue;
      std::ifstream file(out.File(subfolder + name + "/summary.json"));
      if (!file)
        throw InputError(claim.where + ": section '" + name + "' wrote no summary.json" +
                         (subfolder.empty() ? std::string() : " in " + subfolder));
      summaries[name] = Json::parse(file);
    }
  return summaries;
}

}  // namespace

ReportSpec ReadReportSpec(const TomlContext& c, const ResolvedParameters& params) {
  ReportSpec spec;
  ReadSettings(c, spec, kReportFields);
  if (!c.table.get("title")) spec.title = spec.name;
  const toml::array* claims = ArrayOfTables(c, "claim");
  if (!claims || claims->empty()) throw InputError(c.Where(nullptr) + c.Field("claim") + ": a report needs at least one [[" + c.path + ".claim]]");
  const std::vector<std::string> earlier =
      SectionFoldersBefore(c.file, static_cast<long>(c.table.source().begin.line), c.Where(nullptr) + c.path);
  for (std::size_t k = 0; k < claims->size(); ++k) {
    const TomlContext e = Element(c, *claims, k, "claim");
    e.CheckKeys(SettingKeys<ReportClaim>(kClaimFields, SettingKeys<ReportClaim>(kClaimTextFields)));
    ReportClaim claim;
    claim.where = e.Where(nullptr) + e.path;
    ReadSettingValues(e, claim, kClaimTextFields);
    ReadSettingValues(e, claim, kClaimFields);
    claim.model.clear(), claim.versus.clear();  // set below, once checked
    for (const char* key : {"model", "versus"}) {
      const auto source = e.String(key);
      if (!source) continue;
      const std::string where = e.Where(e.table.get(key)) + e.Field(key);
      const std::string folder = SplitSource(*source, where).first;
      if (std::find(earlier.begin(), earlier.end(), folder) == earlier.end()) {
        std::string list;
        for (const auto& name : earlier) list += (list.empty() ? "" : ", ") + name;
        throw InputError(where + ": '" + folder + "' is no section before this report; allowed: " +
                         (list.empty() ? std::string("(none)") : list));
      }
      (std::string(key) == "model" ? claim.model : claim.versus) = *source;
    }
    const std::string as = kClaimComparisonNames[static_cast<int>(claim.comparison)];
    if ((claim.comparison == ClaimComparison::value) != claim.versus.empty())
      throw InputError(e.Where(e.table.get(claim.versus.empty() ? "as" : "versus")) + e.Field("versus") +
                       (claim.versus.empty() ? ": missing; as = \"" + as + "\" compares model with versus"
                                             : std::string(": given, but as = \"value\" uses the model alone; set as = \"ratio\" or \"change\"")));
    if (claim.scale == 0.0) throw InputError(e.Where(e.table.get("scale")) + e.Field("scale") + ": 0; allowed: any non-zero factor");
    if ((e.table.get("agree_within") != nullptr) == claim.agree_within_percent.has_value())
      throw InputError(e.Where(nullptr) + e.path + ": give exactly one of agree_within (in unit) and agree_within_percent");
    if (const toml::node* node = e.table.get("images")) {
      const toml::array* images = node->as_array();
      if (!images) throw InputError(e.Where(node) + e.Field("images") + ": expected an array of file names");
      for (const auto& image : *images) {
        const auto* name = image.as_string();
        const std::string text = name ? name->get() : std::string();
        if (!name || text.empty() || text.front() == '/' || text.find("..") != std::string::npos)
          throw InputError(e.Where(&image) + e.Field("images") + ": expected a path inside the study's output, e.g. \"fig14_step_upward/response.png\"");
        claim.images.push_back(text);
      }
    }
    spec.claims.push_back(std::move(claim));
  }
  if (const toml::table* table = c.Table("calibrated")) {
    const TomlContext k{*table, c.file, c.Field("calibrated")};
    ReportCalibrated calibrated = CalibratedDefaults();
    ReadSettings(k, calibrated, kCalibratedFields);
    calibrated.where = k.Where(nullptr) + k.path;
    // The values come from the optimisation that finds them, never typed here, so a rerun of
    // that optimisation changes the column.
    if (!table->get("design_from"))
      throw InputError(calibrated.where + ".design_from: missing; the calibrated column reads its parameters from an "
                       "optimisation's summary.json: design_from = { summary = \"...\", section = \"...\" }");
    try {
      calibrated.design = ReadDesignPoint(k, params);
    } catch (const InputError& error) {
      throw InputError(std::string(error.what()) + " (the report's calibrated column reads its parameters from it: run the "
                       "study that writes it first)");
    }
    if (calibrated.design.values.empty())
      throw InputError(calibrated.where + ".design_from: the optimisation sets no parameter; nothing to calibrate");
    spec.calibrated = std::move(calibrated);
  }
  return spec;
}

std::vector<std::string> ReportSourceFolders(const ReportSpec& spec) {
  std::vector<std::string> folders;
  for (const auto& claim : spec.claims)
    for (const std::string* source : {&claim.model, &claim.versus}) {
      if (source->empty()) continue;
      const std::string name = SplitSource(*source, claim.where).first;
      if (std::find(folders.begin(), folders.end(), name) == folders.end()) folders.push_back(name);
    }
  return folders;
}

ResolvedParameters CalibratedParameters(const ReportSpec& spec, const ResolvedParameters& params) {
  if (!spec.calibrated) throw std::logic_error("CalibratedParameters: the report has no calibrated column");
  ResolvedParameters calibrated = params;
  for (const auto& [name, value] : spec.calibrated->design.values) {
    double* field = FindField(calibrated.params, name);
    if (!field) throw InputError(spec.calibrated->where + ": '" + name + "' is not a model parameter");
    *field = value;
    calibrated.origin[name] = spec.calibrated->design.source;
  }
  try {
    Validate(calibrated.params);
  } catch (const ValidationError& error) {
    throw InputError(spec.calibrated->where + ": the calibrated parameters are invalid: " + error.what());
  }
  return calibrated;
}

ClaimOutcome EvaluateClaim(const ReportClaim& claim, const Json& summaries) {
  double value = NumberAt(summaries, claim.model, claim);
  if (claim.comparison != ClaimComparison::value) {
    const double versus = NumberAt(summaries, claim.versus, claim);
    if (versus == 0.0) throw InputError(claim.where + ": versus is 0; a ratio or change needs a non-zero reference");
    value = claim.comparison == ClaimComparison::ratio ? value / versus : value / versus - 1.0;
  }
  ClaimOutcome outcome;
  outcome.model = value * claim.scale;
  outcome.tolerance = claim.agree_within_percent ? *claim.agree_within_percent / 100.0 * std::fabs(claim.paper) : claim.agree_within;
  outcome.agree = std::fabs(outcome.model - claim.paper) <= outcome.tolerance;
  return outcome;
}

std::string ReportMarkdown(const ReportSpec& spec, const std::vector<ClaimOutcome>& outcomes,
                           const std::vector<ClaimOutcome>& calibrated) {
  const bool second = spec.calibrated.has_value();
  if (second && calibrated.size() != outcomes.size())
    throw std::invalid_argument("ReportMarkdown: one calibrated outcome per claim expected");
  int agree = 0;
  for (const auto& o : outcomes) agree += o.agree ? 1 : 0;
  std::ostringstream md;
  md << "# " << InlineText(spec.title) << "\n\n";
  if (!spec.introduction.empty()) md << spec.introduction << "\n\n";
  md << "**" << outcomes.size() << " claims: " << agree << " agree with the paper, " << outcomes.size() - agree
     << " differ.** Every model number below is read from the summaries this study run wrote "
        "(generated by clutchopt " << kVersion << "); \"agree\" means within the stated tolerance.\n\n";
  if (second) {
    // What the calibrated parameters explain: each claim's pair of verdicts, so a reader sees
    // which differences the calibrated constants remove and which remain.
    int calibrated_agree = 0;
    std::vector<std::size_t> explained, remain, lost;
    for (std::size_t k = 0; k < outcomes.size(); ++k) {
      calibrated_agree += calibrated[k].agree ? 1 : 0;
      if (!outcomes[k].agree) (calibrated[k].agree ? explained : remain).push_back(k);
      else if (!calibrated[k].agree) lost.push_back(k);
    }
    const ReportCalibrated& c = *spec.calibrated;
    const std::string label = InlineText(c.label);
    md << "**With the " << label << ": " << calibrated_agree << " agree, " << outcomes.size() - static_cast<std::size_t>(calibrated_agree)
       << " differ.** The column \"" << label << "\" is every claim again with " << CalibratedValuesText(c)
       << ", the optimum of " << InlineText(c.design.source) << "; every other parameter is the first column's. The sections the "
          "claims read ran a second time with these values (their products are in `" << spec.name << "/"
       << kCalibratedSubfolder << "/`).\n\n";
    md << "## What the " << label << " explains\n\n";
    auto list = [&](const char* heading, const std::vector<std::size_t>& claims) {
      md << heading << " (" << claims.size() << ")" << (claims.empty() ? ": none.\n\n" : ":\n\n");
      for (std::size_t k : claims) {
        const ReportClaim& claim = spec.claims[k];
        md << "- " << InlineText(claim.group + ": " + claim.claim + ": paper " + Shown(claim.paper, claim.unit, claim.comparison) +
                                 ", model " + Shown(outcomes[k].model, claim.unit, claim.comparison) + ", " + c.label + " " +
                                 Shown(calibrated[k].model, claim.unit, claim.comparison))
           << "\n";
      }
      if (!claims.empty()) md << "\n";
    };
    list("Differ with the first column's parameters and agree with the calibrated ones", explained);
    list("Differ with both", remain);
    list("Agree with the first column's parameters and differ with the calibrated ones", lost);
  }
  std::vector<std::string> groups;
  for (const auto& claim : spec.claims)
    if (std::find(groups.begin(), groups.end(), claim.group) == groups.end()) groups.push_back(claim.group);
  for (const auto& group : groups) {
    md << "## " << InlineText(group) << "\n\n| claim | paper | model | tolerance | verdict |";
    if (second) md << " " << TableCell(spec.calibrated->label) << " | verdict |";
    md << "\n|---|---|---|---|---|" << (second ? "---|---|" : "") << "\n";
    std::vector<std::string> reasons;
    std::vector<std::string> images;
    for (std::size_t k = 0; k < spec.claims.size(); ++k) {
      const ReportClaim& claim = spec.claims[k];
      if (claim.group != group) continue;
      const ClaimOutcome& o = outcomes[k];
      std::string verdict = o.agree ? "agrees" : "**differs**";
      if (!o.agree) {
        reasons.push_back(InlineText(claim.claim + ": " + (claim.why.empty() ? std::string("no reason given in the study file.") : claim.why)));
        verdict += " (" + std::to_string(reasons.size()) + ")";
      }
      md << "| " << TableCell(claim.claim) << " | " << TableCell(Shown(claim.paper, claim.unit, claim.comparison))
         << (claim.paper_text.empty() ? "" : " (\"" + TableCell(claim.paper_text) + "\")") << " | "
         << TableCell(Shown(o.model, claim.unit, claim.comparison)) << " | ±"
         << TableCell(claim.comparison == ClaimComparison::change && claim.unit == "1"
                          ? Shown(o.tolerance, claim.unit, claim.comparison).substr(1)
                          : Shown(o.tolerance, claim.unit, ClaimComparison::value))
         << " | " << verdict << " |";
      if (second)
        md << " " << TableCell(Shown(calibrated[k].model, claim.unit, claim.comparison)) << " | "
           << (calibrated[k].agree ? "agrees" : "**differs**") << " |";
      md << "\n";
      for (const auto& image : claim.images)
        if (std::find(images.begin(), images.end(), image) == images.end()) images.push_back(image);
    }
    if (!reasons.empty()) {
      // The reasons are the study file's, written for the first column's parameters.
      md << (second ? "\nWhere the first column differs:\n" : "\nWhere they differ:\n");
      for (std::size_t r = 0; r < reasons.size(); ++r) md << r + 1 << ". " << reasons[r] << "\n";
    }
    md << "\n";
    for (const auto& image : images) md << "![" << image << "](" << image << ")\n\n";
  }
  md << "## Where the numbers come from\n\n";
  if (second)
    md << "The " << InlineText(spec.calibrated->label) << " column reads the same pointers in `" << spec.name << "/" << kCalibratedSubfolder
       << "/FOLDER/summary.json`.\n\n";
  md << "| claim | model | versus |\n|---|---|---|\n";
  for (const auto& claim : spec.claims)
    md << "| " << TableCell(claim.claim) << " | `" << TableCell(claim.model) << "` | "
       << (claim.versus.empty() ? "" : "`" + TableCell(claim.versus) + "`") << " |\n";
  return md.str();
}

Json RunReportSection(const TomlContext& context, const ResolvedParameters& params, const OutputDirectory& out,
                      const std::string& folder) {
  const ReportSpec spec = ReadReportSpec(context, params);
  const Json summaries = ReadSourceSummaries(spec, out, "");
  const Json calibrated_summaries =
      spec.calibrated ? ReadSourceSummaries(spec, out, folder + "/" + kCalibratedSubfolder + "/") : Json::object();
  std::vector<ClaimOutcome> outcomes;
  std::vector<ClaimOutcome> calibrated;
  for (const auto& claim : spec.claims) {
    outcomes.push_back(EvaluateClaim(claim, summaries));
    if (spec.calibrated) calibrated.push_back(EvaluateClaim(claim, calibrated_summaries));
    for (const auto& image : claim.images)
      if (!std::filesystem::is_regular_file(out.File(image)))
        throw InputError(claim.where + ".images: '" + image + "' was not written by this study");
  }
  out.Write("REPORT.md", ReportMarkdown(spec, outcomes, calibrated));
  std::ostringstream csv;
  csv << "group,claim,paper,paper_text,unit,model,tolerance,agree,model_source,versus_source,why,calibrated_model,calibrated_agree\n";
  Json claims = Json::array();
  int agree = 0;
  int calibrated_agree = 0;
  for (std::size_t k = 0; k < spec.claims.size(); ++k) {
    const ReportClaim& c = spec.claims[k];
    const ClaimOutcome& o = outcomes[k];
    agree += o.agree ? 1 : 0;
    csv << CsvField(c.group) << ',' << CsvField(c.claim) << ',' << FormatNumber(c.paper) << ',' << CsvField(c.paper_text)
        << ',' << CsvField(c.unit) << ',' << FormatNumber(o.model) << ',' << FormatNumber(o.tolerance) << ','
        << (o.agree ? "true" : "false") << ',' << CsvField(c.model) << ',' << CsvField(c.versus) << ',' << CsvField(c.why)
        << ',';
    Json entry = {{"group", c.group}, {"claim", c.claim}, {"paper", c.paper}, {"unit", c.unit}, {"model", o.model},
                  {"tolerance", o.tolerance}, {"agree", o.agree}};
    if (spec.calibrated) {
      calibrated_agree += calibrated[k].agree ? 1 : 0;
      csv << FormatNumber(calibrated[k].model) << ',' << (calibrated[k].agree ? "true" : "false");
      entry["calibrated_model"] = calibrated[k].model;
      entry["calibrated_agree"] = calibrated[k].agree;
    } else {
      csv << ',';
    }
    csv << '\n';
    claims.push_back(entry);
  }
  out.Write(folder + "/claims.csv", csv.str());
  Json summary = {{"kind", "report"},       {"name", spec.name},
                  {"title", spec.title},    {"clutchopt_version", kVersion},
                  {"claims", claims.size()}, {"agree", agree},
                  {"differ", static_cast<int>(claims.size()) - agree},
                  {"report", "REPORT.md"},   {"claim_list", claims},
                  {"files", {"REPORT.md", folder + "/claims.csv", folder + "/summary.json"}}};
  if (spec.calibrated) {
    Json calibration = DesignPointJson(spec.calibrated->design);
    calibration["label"] = spec.calibrated->label;
    calibration["agree"] = calibrated_agree;
    calibration["differ"] = static_cast<int>(claims.size()) - calibrated_agree;
    calibration["sections_run_again"] = ReportSourceFolders(spec);
    calibration["folder"] = folder + "/" + kCalibratedSubfolder;
    summary["calibrated"] = calibration;
  }
  out.Write(folder + "/summary.json", summary.dump(2) + "\n");
  return summary;
}

namespace {

// [[report]]: claims of a paper against the summaries of the sections before it.
void CheckReportSection(const TomlContext& section, const ResolvedParameters& params) {
  const ReportSpec spec = ReadReportSpec(section, params);
  if (spec.calibrated) CalibratedParameters(spec, params);
}

Json RunReport(const TomlContext& section, const ResolvedParameters& params, const OutputDirectory& out, const std::string& folder) {
  return RunReportSection(section, params, out, folder);
}

}  // namespace

SectionWork EstimateReportWork() { return {0.0, "reads the other sections' results"}; }

namespace {

std::vector<KeyRow> ReportKeyRows() {
  std::vector<KeyRow> rows = KeyRows<ReportSpec>(kReportFields);
  for (auto&& more : {KeyRows<ReportClaim>(kClaimTextFields, "claim[]."), KeyRows<ReportClaim>(kClaimFields, "claim[]."),
                      KeyRowsOf(CalibratedDefaults(), kCalibratedFields, "calibrated.")})
    rows.insert(rows.end(), more.begin(), more.end());
  return rows;
}

}  // namespace

StudySectionKind ReportSectionKind() {
  return SingleRunKind{.check = CheckReportSection,
                       .run = RunReport,
                       .keys = ReportKeyRows,
                       .estimate = [](const TomlContext&) { return EstimateReportWork(); }};
}

}  // namespace clutchopt
