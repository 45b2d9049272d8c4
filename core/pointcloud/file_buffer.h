#pragma once
// A whole file in memory, read with one read() and without zero-filling the buffer first
// (the fast path of the PCD/PLY readers).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>

#include "core/pointcloud/scratch_buffer.h"

namespace s4d {

struct FileBuffer {
  std::unique_ptr<std::uint8_t[]> data;
  std::size_t size = 0;
  const std::uint8_t* begin() const { return data.get(); }
};

// Throws FormatError(path, ...) when the file cannot be opened or read.
int openForReading(const std::filesystem::path& path);  // FormatError when it cannot
void closeFile(int fd);
FileBuffer readFileBuffer(const std::filesystem::path& path);

// Size of the open file `fd` (a regular file), and reading all of it into `out`.
std::size_t regularFileSize(const std::filesystem::path& path, int fd);
std::size_t readAll(const std::filesystem::path& path, int fd, std::uint8_t* out, std::size_t size);

// Calls fn(data, size) with the whole file read (one read) into this thread's reusable
// scratch memory; the bytes are valid only during the call.
template <typename Fn>
auto withFileBytes(const std::filesystem::path& path, Fn&& fn) {
  const int fd = openForReading(path);
  struct Closer {
    int fd;
    ~Closer() { closeFile(fd); }
  } closer{fd};
  const std::size_t size = regularFileSize(path, fd);
  ScratchBuffer buf(size, ScratchBuffer::kFileBytes);
  const std::size_t n = readAll(path, fd, buf.data(), size);
  return fn(static_cast<const std::uint8_t*>(buf.data()), n);
}

}  // namespace s4d
