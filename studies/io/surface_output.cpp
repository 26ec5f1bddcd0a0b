#include "studies/io/surface_output.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "model/quasi_static.hpp"

#include "studies/io/gnuplot_script.hpp"
#include "studies/io/parameter_json.hpp"
#include "studies/io/text.hpp"
#include "studies/io/version.hpp"

namespace clutchopt {
namespace {

// How an axis or the fixed point is recorded: an operating key written in another unit
// (piston_travel_mm) as written, its column, values and range in that unit; any other name
// in SI (a parameter's NAME_mm as NAME_m, as a [[doe]] factor's column).
WrittenName Recorded(const std::string& variable, const WrittenName& written) {
  return FindOperatingKey(variable) ? written : WrittenName{};
}

// The grid values of an axis as recorded.
std::vector<double> RecordedValues(const std::vector<double>& si_values, const WrittenName& recorded) {
  std::vector<double> values;
  for (double v : si_values) values.push_back(recorded.Shown(v));
  return values;
}

}  // namespace

Json WriteSurface(const SurfaceResult& s, const ResolvedParameters& params, const OutputDirectory& out,
                            const std::string& prefix) {
  const WrittenName x_recorded = Recorded(s.spec.x.variable, s.spec.x_written);
  const WrittenName y_recorded = Recorded(s.spec.y.variable, s.spec.y_written);
  const WrittenName at_recorded = Recorded(s.spec.at_variable, s.spec.at_written);
  const std::string xname = x_recorded.name.empty() ? SurfaceColumnName(s.spec.x.variable) : x_recorded.name;
  const std::string yname = y_recorded.name.empty() ? SurfaceColumnName(s.spec.y.variable) : y_recorded.name;
  const std::vector<double> xs = RecordedValues(s.x, x_recorded), ys = RecordedValues(s.y, y_recorded);
  std::ostringstream csv;
  csv << xname << ',' << yname << ',' << s.spec.output << '\n';
  for (std::size_t i = 0; i < xs.size(); ++i) {
    for (std::size_t j = 0; j < ys.size(); ++j)
      csv << FormatNumber(xs[i]) << ',' << FormatNumber(ys[j]) << ',' << FormatNumber(s.At(i, j)) << '\n';
    csv << '\n';
  }
  out.Write(prefix + "surface.csv", csv.str());

  const auto [min_it, max_it] = std::minmax_element(s.values.begin(), s.values.end());
  auto location = [&](std::vector<double>::const_iterator it) {
    const auto index = static_cast<std::size_t>(it - s.values.begin());
    return Json{{xname, xs[index / ys.size()]}, {yname, ys[index % ys.size()]}, {s.spec.output, *it}};
  };
  const bool sign_change = *min_it < 0.0 && *max_it > 0.0;
  Json summary = {
      {"kind", "surface"},
      {"name", s.spec.name},
      {"title", s.spec.title},
      {"clutchopt_version", kVersion},
      {"output", s.spec.output},
      {"x", {{"variable", x_recorded.Shown(s.spec.x.variable)}, {"column", xname}, {"from", x_recorded.Shown(s.spec.x.from)}, {"to", x_recorded.Shown(s.spec.x.to)},
             {"points", s.spec.x.points}, {"log", s.spec.x.log}}},
      {"y", {{"variable", y_recorded.Shown(s.spec.y.variable)}, {"column", yname}, {"from", y_recorded.Shown(s.spec.y.from)}, {"to", y_recorded.Shown(s.spec.y.to)},
             {"points", s.spec.y.points}, {"log", s.spec.y.log}}},
      {"fixed_operating_point", {{at_recorded.Shown(s.spec.at_variable), at_recorded.Shown(s.spec.at_value)}}},
      {"minimum", location(min_it)},
      {"maximum", location(max_it)},
      {"output_changes_sign", sign_change},
      {"parameters", ParametersToJson(params)},
      {"files", {prefix + "surface.csv", prefix + "surface.gp", prefix + "surface.png", prefix + "surface.svg"}}};
  out.Write(prefix + "summary.json", summary.dump(2) + "\n");

  std::ostringstream plot;
  plot << "set title " << GnuplotQuote(s.spec.title.empty() ? s.spec.output : s.spec.title) << " noenhanced\n"
       << "set xlabel " << GnuplotQuote(xname) << " noenhanced\n"
       << "set ylabel " << GnuplotQuote(yname) << " noenhanced\n"
       << "set cblabel " << GnuplotQuote(s.spec.output) << " noenhanced\n"
       << (s.spec.x.log ? "set logscale x\n" : "") << (s.spec.y.log ? "set logscale y\n" : "")
       << "set xrange [" << FormatNumber(x_recorded.Shown(s.spec.x.from)) << ":" << FormatNumber(x_recorded.Shown(s.spec.x.to)) << "]\n"
       << "set yrange [" << FormatNumber(y_recorded.Shown(s.spec.y.from)) << ":" << FormatNumber(y_recorded.Shown(s.spec.y.to)) << "]\n";
  if (s.spec.color_max > s.spec.color_min) {
    const double step = (s.spec.color_max - s.spec.color_min) / 12.0;
    plot << "set cbrange [" << FormatNumber(s.spec.color_min) << ":" << FormatNumber(s.spec.color_max) << "]\n"
         << "set cntrparam levels incremental " << FormatNumber(s.spec.color_min) << "," << FormatNumber(step) << ","
         << FormatNumber(s.spec.color_max) << "\n";
  }
  plot
       << "splot 'surface.csv' using 1:2:3 with pm3d notitle, \\\n"
       << "      'surface.csv' using 1:2:3 with lines nosurface lc rgb 'black' notitle\n";
  const std::string preamble =
      "# Heat map with contours of " + s.spec.output + "; data: surface.csv. Rerun: gnuplot surface.gp\n"
      "set datafile separator ','\nset view map\nset pm3d map\nset contour base\n"
      "set cntrparam levels auto 12\nset cntrlabel onecolor\nunset clabel\nset palette rgbformulae 33,13,10\n";
  out.Write(prefix + "surface.gp", preamble + GnuplotPngAndSvg("surface", plot.str()));
  out.RunGnuplot(prefix + "surface.gp");
  return summary;
}

}  // namespace clutchopt
