// Writing gnuplot scripts: quoting and the common terminal preamble. The scripts are
// kept beside their data so a user can restyle a plot and rerun `gnuplot NAME.gp`.
#pragma once

#include <string>

namespace clutchopt {

/// A gnuplot double-quoted string literal holding `text` as it is, whatever it holds.
/// gnuplot replaces `command` (backquotes) by the command's output anywhere on a line, even
/// inside a double-quoted string, before the string is read: a title with backquotes in a
/// shared study file ran a shell command. So a backquote is written as the octal escape
/// \140, which gnuplot's string reader turns back into a backquote after that substitution.
/// A line break ends a gnuplot command, so it and the other control characters are escapes
/// too (\n, \r, \t, \ooo): a title "first\nsecond" is drawn on two lines. '"' and '\' are
/// escaped as gnuplot reads them; '@' (macros) and '%' are not expanded inside quotes.
inline std::string GnuplotQuote(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '`' || byte < 0x20 || byte == 0x7f) {
      out += '\\';
      out += static_cast<char>('0' + ((byte >> 6) & 7));
      out += static_cast<char>('0' + ((byte >> 3) & 7));
      out += static_cast<char>('0' + (byte & 7));
    } else {
      out += c;
    }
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
