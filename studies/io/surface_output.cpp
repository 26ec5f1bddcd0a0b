#include "studies/io/surface_output.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "studies/io/gnuplot_script.hpp"
#include "studies/io/parameter_json.hpp"
#include "studies/io/text.hpp"
#include "studies/io/version.hpp"

namespace clutchopt {

Json WriteSurface(const SurfaceResult& s, const ResolvedParameters& params, const OutputDirectory& out,
                            const std::string& prefix) {
  const std::string xname = SurfaceColumnName(s.spec.x.variable);
  const std::string yname = SurfaceColumnName(s.spec.y.variable);
  std::ostringstream csv;
  csv << xname << ',' << yname << ',' << s.spec.output << '\n';
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    for (std::size_t j = 0; j < s.y.size(); ++j)
      csv << FormatNumber(s.x[i]) << ',' << FormatNumber(s.y[j]) << ',' << FormatNumber(s.At(i, j)) << '\n';
    csv << '\n';
  }
  out.Write(prefix + "surface.csv", csv.str());

  const auto [min_it, max_it] = std::minmax_element(s.values.begin(), s.values.end());
  auto location = [&](std::vector<double>::const_iterator it) {
    const auto index = static_cast<std::size_t>(it - s.values.begin());
    return Json{{xname, s.x[index / s.y.size()]}, {yname, s.y[index % s.y.size()]}, {s.spec.output, *it}};
  };
  const bool sign_change = *min_it < 0.0 && *max_it > 0.0;
  Json summary = {
      {"kind", "surface"},
      {"name", s.spec.name},
      {"title", s.spec.title},
      {"clutchopt_version", kVersion},
      {"output", s.spec.output},
      {"x", {{"variable", s.spec.x.variable}, {"column", xname}, {"from", s.spec.x.from}, {"to", s.spec.x.to}, {"points", s.spec.x.points}, {"log", s.spec.x.log}}},
      {"y", {{"variable", s.spec.y.variable}, {"column", yname}, {"from", s.spec.y.from}, {"to", s.spec.y.to}, {"points", s.spec.y.points}, {"log", s.spec.y.log}}},
      {"fixed_operating_point", {{s.spec.at_variable, s.spec.at_value}}},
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
       << "set xrange [" << FormatNumber(s.spec.x.from) << ":" << FormatNumber(s.spec.x.to) << "]\n"
       << "set yrange [" << FormatNumber(s.spec.y.from) << ":" << FormatNumber(s.spec.y.to) << "]\n";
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
