// Writing gnuplot scripts: quoting and the common terminal preamble. The scripts are
// kept beside their data so a user can restyle a plot and rerun `gnuplot NAME.gp`.
#pragma once

#include <string>

namespace clutchopt {

/// A gnuplot double-quoted string literal.
inline std::string GnuplotQuote(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

/// Lines that draw `plot_commands` twice: into NAME.png (pngcairo) and NAME.svg.
inline std::string GnuplotPngAndSvg(const std::string& name, const std::string& plot_commands,
                                    int width = 900, int height = 650) {
  const std::string size = std::to_string(width) + "," + std::to_string(height);
  return "set terminal pngcairo size " + size + " enhanced font 'Sans,11'\n" + "set output " +
         GnuplotQuote(name + ".png") + "\n" + plot_commands + "\nset output\n" + "set terminal svg size " + size +
         " enhanced font 'Sans,11' background rgb 'white'\n" + "set output " + GnuplotQuote(name + ".svg") + "\n" +
         plot_commands + "\nset output\n";
}

}  // namespace clutchopt
