// Shared helpers for the model-file tests: a built-in model with one edit, and the check that a
// parser refuses a text with a message naming the file and the key.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "tendril/host/model_file.hpp"

namespace tendril::host::test {

// The built-in model of `arm` with the first occurrence of `from` replaced by `to`.
inline std::string edited_model(const std::string& arm, const std::string& from,
                                const std::string& to) {
  std::string text(builtin_model_text(arm));
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

// `parse(text, "test.yaml")` must throw a ModelError whose message names `needle` and the file.
template <typename Parse>
void expect_model_error(Parse parse, const std::string& text, const std::string& needle) {
  try {
    parse(text, "test.yaml");
    FAIL() << "no error; expected one mentioning " << needle;
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("test.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace tendril::host::test
