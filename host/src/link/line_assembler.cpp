// LineAssembler: terminators, partial lines, over-long lines.
#include "tendril/link/line_assembler.hpp"

namespace tendril::link {

void LineAssembler::feed(const char* data, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    const char c = data[i];
    if (c == '\n' || c == '\r') {
      if (!discarding_ && !partial_.empty()) lines_.push_back(std::move(partial_));
      partial_.clear();
      discarding_ = false;
    } else if (discarding_) {
      continue;
    } else if (partial_.size() >= max_line_) {
      partial_.clear();
      discarding_ = true;
      ++overflows_;
    } else {
      partial_ += c;
    }
  }
}

std::optional<std::string> LineAssembler::next() {
  if (lines_.empty()) return std::nullopt;
  std::string line = std::move(lines_.front());
  lines_.pop_front();
  return line;
}

void LineAssembler::clear() {
  partial_.clear();
  lines_.clear();
  discarding_ = false;
}

}  // namespace tendril::link
