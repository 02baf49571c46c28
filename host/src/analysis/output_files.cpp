// Output directory checks, text files and CSV tables.
#include "tendril/host/analysis/output_files.hpp"

#include <cmath>
#include <cstdio>
#include <system_error>

namespace tendril::host::analysis {

void prepare_output_dir(const std::filesystem::path& dir) {
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec))
    throw OutputError("the output directory '" + dir.string() + "' is a file, not a directory");
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw OutputError("cannot create the output directory '" + dir.string() + "': " + ec.message());
  const std::filesystem::path probe = dir / ".tendril-write-test";
  {
    std::ofstream f(probe);
    if (!f || !(f << "ok") || !(f.flush()))
      throw OutputError("cannot write in the output directory '" + dir.string() +
                        "' (permission denied or no space)");
  }
  std::filesystem::remove(probe, ec);
}

void write_text_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw OutputError("cannot create '" + path.string() + "'");
  f << text;
  f.flush();
  if (!f) throw OutputError("writing '" + path.string() + "' failed");
}

CsvWriter::CsvWriter(const std::filesystem::path& path, const std::vector<std::string>& columns)
    : path_(path), out_(path, std::ios::binary), columns_(columns.size()) {
  if (!out_) throw OutputError("cannot create '" + path.string() + "'");
  for (const std::string& c : columns) text(c);
  end_row();
}

void CsvWriter::separator() {
  if (cells_++ > 0) out_ << ',';
}

CsvWriter& CsvWriter::number(double v) {
  separator();
  if (std::isfinite(v)) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.9g", v == 0.0 ? 0.0 : v);
    out_ << buf;
  }
  return *this;
}

CsvWriter& CsvWriter::text(const std::string& s) {
  separator();
  if (s.find_first_of(",\"\n") == std::string::npos) {
    out_ << s;
  } else {
    out_ << '"';
    for (char c : s) out_ << (c == '"' ? "\"\"" : std::string(1, c));
    out_ << '"';
  }
  return *this;
}

CsvWriter& CsvWriter::empty() {
  separator();
  return *this;
}

void CsvWriter::end_row() {
  if (cells_ != columns_)
    throw OutputError("'" + path_.string() + "': a row of " + std::to_string(cells_) +
                      " cells under " + std::to_string(columns_) + " columns");
  out_ << '\n';
  cells_ = 0;
}

void CsvWriter::blank_line() {
  out_ << '\n';
}

void CsvWriter::close() {
  out_.flush();
  if (!out_) throw OutputError("writing '" + path_.string() + "' failed");
  out_.close();
}

}  // namespace tendril::host::analysis
