#pragma once
// Helpers of the core/formats tests.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>

#include "core/base/error.h"

namespace s4d::test {

inline void writeText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// Runs `fn`, expects a FormatError whose file() is `file` and whose message contains every
// one of `parts`.
template <typename Fn>
void expectFormatError(Fn&& fn, const std::filesystem::path& file,
                       std::initializer_list<std::string> parts) {
  try {
    fn();
    ADD_FAILURE() << "expected a FormatError for " << file;
  } catch (const FormatError& e) {
    EXPECT_EQ(e.file(), file.string());
    for (const std::string& part : parts)
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos)
          << "message '" << e.what() << "' lacks '" << part << "'";
  }
}

}  // namespace s4d::test
