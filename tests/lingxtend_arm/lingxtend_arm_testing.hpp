// What the virtual LingXtend's tests share: its output as lines.
#pragma once

#include <sstream>
#include <string>
#include <vector>

namespace tendril::sim::test {

// The non-empty lines of `text`, without their CR LF.
inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) {
    while (!l.empty() && (l.back() == '\r' || l.back() == '\n')) l.pop_back();
    if (!l.empty()) v.push_back(l);
  }
  return v;
}

}  // namespace tendril::sim::test
