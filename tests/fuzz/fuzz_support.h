#pragma once
// Shared by the libFuzzer targets: the input as a file for parsers that only take a path,
// and the rule that only FormatError may leave a parser (anything else escapes
// LLVMFuzzerTestOneInput, std::terminate aborts, and libFuzzer reports it as a crash).

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/base/error.h"
#include "core/base/log.h"

namespace s4d::fuzz {

// A per-process scratch folder (parallel fuzzing jobs must not share files), in RAM when
// /dev/shm exists: the project target fsyncs on every open.
inline const std::filesystem::path& scratchDir() {
  // Never destroyed, so the exit handler that removes it can still read it.
  static const std::filesystem::path* dir = [] {
    const std::filesystem::path base = std::filesystem::is_directory("/dev/shm")
                                           ? std::filesystem::path("/dev/shm")
                                           : std::filesystem::temp_directory_path();
    auto* d = new std::filesystem::path(base / ("s4d-fuzz-" + std::to_string(::getpid())));
    std::filesystem::create_directories(*d);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(*dir, ec);
    });
    // Parsers warn about odd input: keep the fuzzer's output readable.
    log::setLevel(log::Level::Off);
    return d;
  }();
  return *dir;
}

// Writes the input to <scratch>/<name> (replaced on every call) and returns the path.
inline std::filesystem::path inputFile(const std::uint8_t* data, std::size_t size,
                                       const std::string& name) {
  const auto path = scratchDir() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

// Runs one parse; FormatError is the parser's documented way to refuse input.
template <class Parse>
void refusesOnlyWithFormatError(Parse&& parse) {
  try {
    parse();
  } catch (const FormatError&) {
  }
}

}  // namespace s4d::fuzz
