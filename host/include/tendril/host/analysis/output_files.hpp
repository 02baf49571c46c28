// Writing the analyses' files: CSV tables and text, with one clear error when a file cannot be
// written (the directory is missing, read-only or full).
#pragma once

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace tendril::host::analysis {

// A file of the output directory cannot be created or written. The message names the path.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Creates `dir` (and its parents) if needed and checks that a file can be written in it.
// Throws OutputError naming the directory and the reason.
void prepare_output_dir(const std::filesystem::path& dir);

// Writes `text` to `path`; throws OutputError.
void write_text_file(const std::filesystem::path& path, const std::string& text);

// A CSV table: a header row of column names (with units in them), then rows of cells.
// Numbers are written with 9 significant digits; a missing value is an empty cell, which
// gnuplot and spreadsheet programs read as missing.
class CsvWriter {
 public:
  CsvWriter(const std::filesystem::path& path, const std::vector<std::string>& columns);
  CsvWriter& number(double v);            // NaN or infinite: an empty cell
  CsvWriter& text(const std::string& s);  // quoted when it holds a comma or a quote
  CsvWriter& empty();
  void end_row();     // throws OutputError when the row count does not match
  void blank_line();  // separates data blocks (gnuplot's `index`)
  void close();       // flushes; throws OutputError on a write failure

 private:
  void separator();
  std::filesystem::path path_;
  std::ofstream out_;
  std::size_t columns_;
  std::size_t cells_ = 0;
};

}  // namespace tendril::host::analysis
