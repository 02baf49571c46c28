// Markdown pieces for the reports (internal).
#pragma once

#include <string>
#include <vector>

namespace tendril::host::analysis::md {

// A table: a header row, a rule, then the rows; a '|' inside a cell is escaped.
inline std::string table(const std::vector<std::string>& header,
                         const std::vector<std::vector<std::string>>& rows) {
  auto line = [](const std::vector<std::string>& cells) {
    std::string s = "|";
    for (const std::string& c : cells) {
      std::string e;
      for (char ch : c) e += ch == '|' ? std::string("\\|") : std::string(1, ch);
      s += " " + e + " |";
    }
    return s + "\n";
  };
  std::string s = line(header);
  s += "|";
  for (std::size_t i = 0; i < header.size(); ++i) s += "---|";
  s += "\n";
  for (const auto& r : rows) s += line(r);
  return s;
}

// A list of files as links.
inline std::string file_list(const std::vector<std::string>& files) {
  std::string s;
  for (const std::string& f : files) s += "- [" + f + "](" + f + ")\n";
  return s;
}

}  // namespace tendril::host::analysis::md
