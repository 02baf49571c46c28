// Writing a figure's script for both terminals and running it.
#include "gnuplot_script.hpp"

#include <system_error>

#include "tendril/host/analysis/gnuplot.hpp"
#include "tendril/host/analysis/output_files.hpp"

namespace tendril::host::analysis {

std::string gnuplot_preamble() {
  return "set encoding utf8\n"
         "set datafile separator ','\n"
         "set datafile columnheaders\n"
         "set grid lc rgb '#dddddd'\n";
}

std::string gp_string(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

std::vector<std::string> render_figure(const std::filesystem::path& dir, const std::string& name,
                                       int width_px, int height_px, const std::string& body) {
  const std::string size = std::to_string(width_px) + "," + std::to_string(height_px);
  std::string script = "# " + name + ": drawn by `tendril analyze`; rerun with `gnuplot " + name +
                       ".gp` in this directory.\n" + gnuplot_preamble();
  script +=
      "set terminal pngcairo size " + size + " font 'Sans,11' noenhanced background '#ffffff'\n";
  script += "set output " + gp_string(name + ".png") + "\n" + body + "\nunset output\nreset\n";
  script += gnuplot_preamble();
  script += "set terminal svg size " + size + " font 'Sans,11' noenhanced background '#ffffff'\n";
  script += "set output " + gp_string(name + ".svg") + "\n" + body + "\nunset output\n";
  write_text_file(dir / (name + ".gp"), script);
  run_gnuplot(dir, name + ".gp");
  for (const char* ext : {".png", ".svg"}) {
    std::error_code ec;
    if (std::filesystem::file_size(dir / (name + ext), ec) == 0 || ec)
      throw ToolError("gnuplot ran '" + (dir / (name + ".gp")).string() + "' but made no " + name +
                      ext);
  }
  return {name + ".gp", name + ".png", name + ".svg"};
}

}  // namespace tendril::host::analysis
