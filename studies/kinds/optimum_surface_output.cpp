#include "studies/kinds/optimum_surface_output.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "studies/io/gnuplot_script.hpp"
#include "studies/io/parameter_json.hpp"
#include "studies/io/section_diaphragm.hpp"
#include "studies/io/text.hpp"
#include "studies/io/toml_fields.hpp"
#include "studies/io/version.hpp"

namespace clutchopt {
namespace {

constexpr int kCellFailed = 3;  // status code of a failed cell in cells.csv (the engine's failures)

// A qualitative palette for the active sets, without greys (grey marks infeasible cells);
// cycled when there are more sets.
constexpr const char* kSetColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#17becf",
                                       "#bcbd22", "#aec7e8", "#ffbb78", "#98df8a", "#ff9896", "#c5b0d5", "#c49c94", "#f7b6d2",
                                       "#9edae5", "#dbdb8d", "#393b79", "#637939", "#8c6d31", "#843c39", "#7b4173", "#3182bd"};

bool Usable(const OptimumSurfaceOutput& at, const engine::CaseRecord& r) {
  return r.done && r.outputs.size() == at.count && r.inputs.size() >= 3;
}

int StatusCode(const OptimumSurfaceOutput& at, const engine::CaseRecord& r) {
  return Usable(at, r) ? static_cast<int>(r.outputs[at.status]) : kCellFailed;
}

const char* StatusText(int code) {
  switch (code) {
    case kCellOptimal: return "optimal";
    case kCellNotConverged: return "feasible, not converged";
    case kCellInfeasible: return "infeasible";
    default: return "failed";
  }
}

// A free text as one CSV field that gnuplot's plain comma splitting also reads: commas become
// semicolons, quotes apostrophes, line breaks spaces.
std::string PlainField(std::string text) {
  for (char& c : text) c = c == ',' ? ';' : c == '"' ? '\'' : (c == '\n' || c == '\r') ? ' ' : c;
  return text;
}

std::string JoinWithSeparator(const std::vector<std::string>& names, const std::string& separator) {
  std::string text;
  for (const auto& n : names) text += (text.empty() ? "" : separator) + n;
  return text;
}

// "A".."Z", then "AA"...
std::string SetLabel(std::size_t index) {
  std::string label;
  for (std::size_t k = index + 1; k > 0; k = (k - 1) / 26) label.insert(label.begin(), char('A' + (k - 1) % 26));
  return label;
}

}  // namespace

OptimumSurfaceCounts CountCells(const OptimumSurfaceSpec& spec, const OptimumSurfaceLayout& layout,
                                const std::vector<engine::CaseRecord>& records_by_id) {
  const auto at = OptimumSurfaceOutputLayout(spec.problem.design.variables.size(), layout.group_names.size());
  OptimumSurfaceCounts counts;
  for (const auto& r : records_by_id) {
    ++counts.cells;
    switch (StatusCode(at, r)) {
      case kCellOptimal: ++counts.optimal; break;
      case kCellNotConverged: ++counts.not_converged; break;
      case kCellInfeasible: ++counts.infeasible; break;
      default: ++counts.failed; break;
    }
  }
  return counts;
}

std::vector<std::string> ActiveSet(const OptimumSurfaceSpec& spec, const OptimumSurfaceLayout& layout,
                                   const engine::CaseRecord& record) {
  const auto& variables = spec.problem.design.variables;
  const auto at = OptimumSurfaceOutputLayout(variables.size(), layout.group_names.size());
  std::vector<std::string> names;
  if (!Usable(at, record)) return names;
  for (std::size_t g = 0; g < layout.group_names.size(); ++g)
    if (record.outputs[at.active + g] != 0.0) names.push_back(layout.group_names[g]);
  for (std::size_t v = 0; v < variables.size(); ++v) {
    const double bound = record.outputs[at.at_bound + v];
    if (bound != 0.0) names.push_back(variables[v].parameter + (bound < 0.0 ? " at lower" : " at upper"));
  }
  return names;
}

Json WriteOptimumSurfaceProducts(const OptimumSurfaceSpec& spec, const ResolvedParameters& params,
                                 const std::vector<engine::CaseRecord>& records_by_id, const OutputDirectory& out,
                                 const std::string& folder) {
  const std::string prefix = folder.empty() ? "" : folder + "/";
  const OptimumSurfaceLayout layout = MakeOptimumSurfaceLayout(spec, params);
  const auto& variables = spec.problem.design.variables;
  const std::size_t n = variables.size(), groups = layout.group_names.size();
  const auto at = OptimumSurfaceOutputLayout(n, groups);
  std::vector<const engine::CaseRecord*> ordered;
  for (const auto& r : records_by_id) ordered.push_back(&r);
  std::stable_sort(ordered.begin(), ordered.end(), [](const auto* a, const auto* b) { return a->id < b->id; });

  // The distinct active sets of the feasible cells, numbered in the order of the cell ids.
  std::vector<std::vector<std::string>> sets;
  std::vector<std::int64_t> set_cells;
  std::map<std::int64_t, std::size_t> set_of;  // cell id -> index into sets
  for (const auto* r : ordered) {
    const int code = StatusCode(at, *r);
    if (code != kCellOptimal && code != kCellNotConverged) continue;
    const auto names = ActiveSet(spec, layout, *r);
    const auto found = std::find(sets.begin(), sets.end(), names);
    const std::size_t index = static_cast<std::size_t>(found - sets.begin());
    if (found == sets.end()) sets.push_back(names), set_cells.push_back(0);
    ++set_cells[index];
    set_of[r->id] = index;
  }

  // cells.csv. Columns 1-9 are fixed (the plots read them): case_id, i, j, x, y, status,
  // status_code_1, feasible_1, objective; then the variables and the rest.
  std::ostringstream csv;
  csv << "case_id,i,j," << spec.x.column << ',' << spec.y.column << ",status,status_code_1,feasible_1,"
      << layout.objective_column;
  for (const auto& v : layout.variable_columns) csv << ',' << v;
  csv << ",max_scaled_violation_1";
  for (std::size_t g = 0; g < groups; ++g) csv << ',' << layout.output_columns[at.margins + g];
  for (std::size_t g = 0; g < groups; ++g) csv << ',' << layout.output_columns[at.active + g];
  for (const auto& v : variables) csv << ',' << v.parameter << ".at_bound";
  csv << ",active_set_label,active_set,start_used,solver,model_evaluations_1,warm_from,error\n";
  for (const auto* r : ordered) {
    const int i = static_cast<int>(r->id % spec.x.points), j = static_cast<int>(r->id / spec.x.points);
    const int code = StatusCode(at, *r);
    const bool usable = code != kCellFailed;
    auto value = [&](std::size_t k) { return usable ? FormatNumber(r->outputs[k]) : std::string(); };
    csv << r->id << ',' << i << ',' << j << ',' << FormatNumber(spec.x.Value(i)) << ',' << FormatNumber(spec.y.Value(j))
        << ',' << StatusText(code) << ',' << code << ',' << value(at.feasible) << ',' << value(at.objective);
    for (std::size_t v = 0; v < n; ++v) csv << ',' << value(at.variables + v);
    csv << ',' << value(at.max_violation);
    for (std::size_t g = 0; g < groups; ++g) csv << ',' << value(at.margins + g);
    for (std::size_t g = 0; g < groups; ++g) csv << ',' << value(at.active + g);
    for (std::size_t v = 0; v < n; ++v) {
      const double bound = usable ? r->outputs[at.at_bound + v] : 0.0;
      csv << ',' << (bound < 0.0 ? "lower" : (bound > 0.0 ? "upper" : ""));
    }
    const auto found = set_of.find(r->id);
    csv << ',' << (found != set_of.end() ? SetLabel(found->second) : "") << ','
        << (usable ? JoinWithSeparator(ActiveSet(spec, layout, *r), "; ") : "") << ',';
    if (usable) {
      csv << (r->outputs[at.start_used] == 0.0 ? "base design" : "warm start") << ','
          << spec.problem.solvers[static_cast<std::size_t>(r->outputs[at.solver])] << ',' << value(at.model_evaluations);
    } else {
      csv << ",,";
    }
    const double from = r->inputs.size() > 2 ? r->inputs[2] : 0.0;
    csv << ',' << (from == 1.0 ? "(i-1 j)" : (from == 2.0 ? "(i j-1)" : "none")) << ','
        << (usable ? "" : PlainField(r->error.empty() ? "outputs missing" : r->error)) << '\n';
  }
  out.Write(prefix + "cells.csv", csv.str());

  // summary.json
  const OptimumSurfaceCounts counts = CountCells(spec, layout, records_by_id);
  auto cell_json = [&](const engine::CaseRecord& r) {
    const int i = static_cast<int>(r.id % spec.x.points), j = static_cast<int>(r.id / spec.x.points);
    Json values = Json::object();
    for (std::size_t v = 0; v < n; ++v) values[layout.variable_columns[v]] = r.outputs[at.variables + v];
    return Json{{"case_id", r.id}, {"i", i}, {"j", j}, {spec.x.column, spec.x.Value(i)}, {spec.y.column, spec.y.Value(j)},
                {layout.objective_column, r.outputs[at.objective]}, {"variables", values},
                {"active_set", ActiveSet(spec, layout, r)}};
  };
  const engine::CaseRecord *best = nullptr, *worst = nullptr;
  const double sign = spec.problem.design.objective.sense == optimize::ObjectiveSense::minimize ? 1.0 : -1.0;
  std::int64_t warm = 0, warm_won = 0, evaluations = 0;
  for (const auto* r : ordered) {
    if (!Usable(at, *r)) continue;
    evaluations += static_cast<std::int64_t>(r->outputs[at.model_evaluations]);
    warm += r->inputs[2] != 0.0;
    warm_won += r->outputs[at.start_used] != 0.0;
    if (r->outputs[at.feasible] == 0.0) continue;
    if (!best || sign * r->outputs[at.objective] < sign * best->outputs[at.objective]) best = r;
    if (!worst || sign * r->outputs[at.objective] > sign * worst->outputs[at.objective]) worst = r;
  }
  Json active_sets = Json::array();
  for (std::size_t s = 0; s < sets.size(); ++s)
    active_sets.push_back({{"label", SetLabel(s)}, {"active", sets[s]}, {"cells", set_cells[s]}});
  Json failures = Json::array();
  for (const auto* r : ordered)
    if (!Usable(at, *r) && failures.size() < 10) failures.push_back({{"case_id", r->id}, {"error", r->error}});
  const std::vector<std::string> files = {prefix + "cells.csv",          prefix + "summary.json",
                                          prefix + "optimum.gp",         prefix + "optimum.png",
                                          prefix + "optimum.svg",        prefix + "active_constraints.gp",
                                          prefix + "active_constraints.png", prefix + "active_constraints.svg"};
  Json summary = {{"kind", "optimum_surface"}, {"name", spec.name}, {"title", spec.title}, {"clutchopt_version", kVersion}};
  summary["surface"] = OptimumSurfaceSpecJson(spec);
  summary["objective"] = {{"name", layout.objective_name}, {"unit", layout.objective_unit}, {"column", layout.objective_column}};
  summary["counts"] = {{"cells", counts.cells},           {"feasible", counts.optimal + counts.not_converged},
                       {"optimal", counts.optimal},       {"feasible_not_converged", counts.not_converged},
                       {"infeasible", counts.infeasible}, {"failed", counts.failed}};
  summary["best_feasible"] = best ? cell_json(*best) : Json(nullptr);
  summary["worst_feasible"] = worst ? cell_json(*worst) : Json(nullptr);
  summary["active_sets"] = active_sets;
  summary["warm_starts"] = {{"cells_with_a_warm_start", warm},
                            {"cells_where_the_warm_start_won", warm_won},
                            {"model_evaluations", evaluations}};
  summary["first_failures"] = failures;
  // A surface of optima without one feasible cell answers nothing it was asked: the run ends
  // with exit code 3 (studies/study_runner.cpp), its tables and plots written all the same.
  if (counts.optimal + counts.not_converged == 0)
    summary["requirements_not_met"] =
        Json::array({"no cell has a feasible optimum: " + std::to_string(counts.infeasible) + " of " + std::to_string(counts.cells) +
                     " cells infeasible, " + std::to_string(counts.failed) + " failed (see cells.csv)"});
  summary["parameters"] = ParametersToJson(params);
  if (spec.problem.diaphragm)  // the cells' diaphragm: its named laws, the user's values kept
    summary["diaphragm_parameters"] = SectionDiaphragmJson(params, *spec.problem.diaphragm)["fields"];
  summary["files"] = files;
  out.Write(prefix + "summary.json", summary.dump(2) + "\n");

  // The plots draw each cell as a box (boxxyerror) centred on its grid point, so that an
  // infeasible or failed cell is drawn as such, never interpolated into its neighbours.
  const double dx = (spec.x.to - spec.x.from) / (spec.x.points - 1), dy = (spec.y.to - spec.y.from) / (spec.y.points - 1);
  const std::string title = spec.title.empty() ? spec.name : spec.title;
  std::ostringstream common;
  common << "set datafile separator ','\n"
         << "dx2 = " << FormatNumber(dx / 2) << "\ndy2 = " << FormatNumber(dy / 2) << "\n"
         << "set xrange [" << FormatNumber(spec.x.from - dx / 2) << ":" << FormatNumber(spec.x.to + dx / 2) << "]\n"
         << "set yrange [" << FormatNumber(spec.y.from - dy / 2) << ":" << FormatNumber(spec.y.to + dy / 2) << "]\n"
         << "set style fill solid 1.0 noborder\nset tics out\n";
  // After `set terminal` (which GnuplotPngAndSvg writes, enhanced): names keep their underscores.
  const std::string labels = "set termoption noenhanced\nset xlabel " + GnuplotQuote(spec.x.column) + "\nset ylabel " +
                             GnuplotQuote(spec.y.column) + "\n";
  const int label_font = std::max(5, std::min(9, 160 / std::max(spec.x.points, spec.y.points)));
  auto infeasible_and_failed = [&](bool titled) {
    auto entry = [&](std::int64_t count, const std::string& text) {
      return titled && count > 0 ? "title " + GnuplotQuote(text + " (" + std::to_string(count) + " cells)") : std::string("notitle");
    };
    return "'cells.csv' skip 1 using ($7 == 2 ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#c8c8c8' " +
           entry(counts.infeasible, "infeasible") +
           ", \\\n     'cells.csv' skip 1 using ($7 == 2 ? $4 : NaN):5 with points pt 2 ps 1.2 lc rgb '#505050' notitle"
           ", \\\n     'cells.csv' skip 1 using ($7 == 3 ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb 'black' " +
           entry(counts.failed, "failed");
  };
  std::ostringstream optimum;
  optimum << labels << "set title " << GnuplotQuote(title) << " . \"\\n\" . "
          << GnuplotQuote(layout.objective_name + " [" + layout.objective_unit + "] at the optimum of each cell")
          << "\nset cblabel " << GnuplotQuote(layout.objective_column) << "\n"
          << "set palette defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', 4 '#fde725')\n"
          << "set bmargin 6\nset key at screen 0.5, screen 0.015 center bottom horizontal\n"
          << "plot 'cells.csv' skip 1 using 4:5:(dx2):(dy2):($7 <= 1 ? $9 : NaN) with boxxyerror lc palette notitle, \\\n"
          << "     " << infeasible_and_failed(true) << ", \\\n"
          << "     'cells.csv' skip 1 using ($7 == 1 ? $4 : NaN):5 with points pt 6 ps 2 lc rgb 'red' "
          << (counts.not_converged > 0 ? "title 'feasible, not converged'" : "notitle") << ", \\\n"
          << "     'cells.csv' skip 1 using 4:5:($7 <= 1 ? sprintf('%.3g', $9) : '') with labels font '," << label_font
          << "' tc rgb 'white' notitle\n";
  out.Write(prefix + "optimum.gp",
            "# The objective at the optimum of every cell (one optimisation per cell); infeasible cells grey\n"
            "# with a cross, failed cells black. Data: cells.csv (column 7 status_code_1: 0 optimal,\n"
            "# 1 feasible not converged, 2 infeasible, 3 failed; column 9 the objective). Rerun: gnuplot optimum.gp\n" +
                common.str() + GnuplotPngAndSvg("optimum", optimum.str(), 900, 800));
  out.RunGnuplot(prefix + "optimum.gp");

  // active_constraints: one colour and letter per distinct active set (column `label_column`
  // of cells.csv). The sets are spelt out below the plot: first what every feasible cell has
  // active, then per set what it adds (+) or lacks (-), wrapped to lines of ~140 characters.
  const std::size_t label_column = 9 + n + 1 + 2 * groups + n + 1;
  std::vector<std::string> core = sets.empty() ? std::vector<std::string>{} : sets.front();
  for (const auto& set : sets)
    std::erase_if(core, [&](const std::string& name) { return std::find(set.begin(), set.end(), name) == set.end(); });
  std::vector<std::string> lines;
  auto add_wrapped = [&](const std::string& head, const std::vector<std::string>& words) {
    std::string line = head;
    for (std::size_t w = 0; w < words.size(); ++w) {
      const std::string word = words[w] + (w + 1 < words.size() ? "," : "");
      if (line.size() + word.size() > 140 && line.size() > head.size()) lines.push_back(line), line = "      ";
      line += " " + word;
    }
    lines.push_back(line);
  };
  if (!sets.empty()) add_wrapped("active in every feasible cell:", core.empty() ? std::vector<std::string>{"(nothing)"} : core);
  for (std::size_t s = 0; s < sets.size(); ++s) {
    std::vector<std::string> words;
    for (const auto& name : sets[s])
      if (std::find(core.begin(), core.end(), name) == core.end()) words.push_back("+ " + name);
    for (const auto& name : core)
      if (std::find(sets[s].begin(), sets[s].end(), name) == sets[s].end()) words.push_back("- " + name);
    if (words.empty()) words.push_back("nothing else");
    add_wrapped(SetLabel(s) + " (" + std::to_string(set_cells[s]) + " cells):", words);
  }
  if (counts.infeasible > 0) lines.push_back("grey with a cross: infeasible (" + std::to_string(counts.infeasible) + " cells)");
  if (counts.failed > 0) lines.push_back("black: failed (" + std::to_string(counts.failed) + " cells)");
  std::ostringstream active;
  active << labels << "set title " << GnuplotQuote(title) << " . \"\\n\" . "
         << GnuplotQuote("active constraints and bounds at the optimum of each cell") << "\n"
         << "unset key\nunset colorbox\nset bmargin " << lines.size() + 4 << "\n";
  for (std::size_t k = 0; k < lines.size(); ++k)
    active << "set label " << k + 1 << " " << GnuplotQuote(lines[k]) << " at character 2, character "
           << FormatNumber(double(lines.size() - k) - 0.2) << " font ',10'\n";
  active << "plot ";
  for (std::size_t s = 0; s < sets.size(); ++s)
    active << (s ? ", \\\n     " : "") << "'cells.csv' skip 1 using (strcol(" << label_column << ") eq '" << SetLabel(s)
           << "' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '" << kSetColours[s % std::size(kSetColours)]
           << "' notitle";
  active << (sets.empty() ? "" : ", \\\n     ") << infeasible_and_failed(false) << ", \\\n"
         << "     'cells.csv' skip 1 using 4:5:(strcol(" << label_column << ")) with labels font '," << label_font
         << "' notitle\n";
  const int height = 720 + 18 * static_cast<int>(lines.size());
  out.Write(prefix + "active_constraints.gp",
            "# Which constraints and variable bounds are active at each cell's optimum: one colour and letter\n"
            "# per distinct active set, spelt out below the plot. Data: cells.csv (column " + std::to_string(label_column) +
                " active_set_label). Rerun: gnuplot active_constraints.gp\n" +
                common.str() + GnuplotPngAndSvg("active_constraints", active.str(), 900, height));
  out.RunGnuplot(prefix + "active_constraints.gp");
  return summary;
}

StudySectionKind OptimumSurfaceSectionKind() {
  return ManyCaseKind<OptimumSurfaceSpec>{.read = ReadOptimumSurfaceSpec,
                                          .make_cases = MakeOptimumSurfaceCases,
                                          .write_products = WriteOptimumSurfaceProducts,
                                          .keys = OptimumSurfaceKeyRows,
                                          .estimate = EstimateOptimumSurfaceWork};
}

}  // namespace clutchopt
