// One figure as a gnuplot script that draws it twice, as PNG (pngcairo) and SVG (internal).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace tendril::host::analysis {

// Settings every figure shares: comma-separated tables read by column name, no enhanced text
// (file and column names have underscores), a white background.
std::string gnuplot_preamble();

// Writes <name>.gp (the body once per terminal), runs gnuplot in `dir` and checks that
// <name>.png and <name>.svg were made. Returns the three file names. Throws ToolError.
std::vector<std::string> render_figure(const std::filesystem::path& dir, const std::string& name,
                                       int width_px, int height_px, const std::string& body);

// A gnuplot string literal: single-quoted, quotes doubled.
std::string gp_string(const std::string& s);

}  // namespace tendril::host::analysis
