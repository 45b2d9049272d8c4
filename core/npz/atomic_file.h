#pragma once
// Writes a file through "<path>.tmp-<pid>" and renames it over `path` on commit(), so
// readers never see half a file. Used where the data is streamed in pieces (npy, npz).

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string_view>

namespace s4d {

class AtomicFileWriter {
 public:
  // Throws FormatError(path, ...) when the temporary file cannot be created.
  explicit AtomicFileWriter(std::filesystem::path path);
  ~AtomicFileWriter();  // removes the temporary file unless committed
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  void write(const void* data, std::size_t size);
  void write(std::string_view data) { write(data.data(), data.size()); }
  std::uint64_t position() const { return position_; }
  // Overwrites bytes at an earlier offset and returns to the end.
  void patch(std::uint64_t offset, std::string_view data);
  // Flushes, syncs and renames into place.
  void commit();
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::filesystem::path tmp_;
  std::FILE* file_ = nullptr;
  std::uint64_t position_ = 0;
};

}  // namespace s4d
