#pragma once
// A whole file in memory, read with one read() and without zero-filling the buffer first
// (the fast path of the PCD/PLY readers).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>

namespace s4d {

struct FileBuffer {
  std::unique_ptr<std::uint8_t[]> data;
  std::size_t size = 0;
  const std::uint8_t* begin() const { return data.get(); }
};

// Throws FormatError(path, ...) when the file cannot be opened or read.
FileBuffer readFileBuffer(const std::filesystem::path& path);

}  // namespace s4d
