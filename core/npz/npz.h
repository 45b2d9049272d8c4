#pragma once
// numpy .npz archives (zip files of .npy entries), as np.savez / np.savez_compressed write
// them: stored or deflated entries, zip64 sizes and offsets. Arrays are streamed from the
// archive straight into their buffers; each entry's CRC-32 is checked.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/npz/atomic_file.h"
#include "core/npz/npy.h"

namespace s4d {

struct NpzEntryInfo {
  std::string name;     // array name: the zip name without ".npy"
  std::string zipName;  // as stored in the archive
  int method = 0;       // 0 stored, 8 deflated
  std::uint32_t crc32 = 0;
  std::uint64_t compressedSize = 0;
  std::uint64_t uncompressedSize = 0;
  std::uint64_t localHeaderOffset = 0;
};

// Reads the archive's directory at construction; arrays are read on demand.
class NpzReader {
 public:
  // Throws FormatError(path, ...) for a missing, truncated or malformed archive.
  explicit NpzReader(std::filesystem::path path);

  const std::filesystem::path& path() const { return path_; }
  const std::vector<NpzEntryInfo>& entries() const { return entries_; }
  std::vector<std::string> names() const;
  bool contains(std::string_view name) const { return find(name) != nullptr; }
  // Throws FormatError(path, "no array 'name' ...") when the archive has no such array.
  NpyArray read(std::string_view name) const;
  std::map<std::string, NpyArray> readAll() const;

 private:
  const NpzEntryInfo* find(std::string_view name) const;
  std::filesystem::path path_;
  std::vector<NpzEntryInfo> entries_;
};

enum class NpzCompression { kStored, kDeflated };

struct NpzWriteOptions {
  NpzCompression compression = NpzCompression::kStored;  // kStored = np.savez
  int deflateLevel = 6;     // zlib level for kDeflated (np.savez_compressed uses 6)
  bool forceZip64 = false;  // zip64 records even for small archives (they are added anyway
                            // when a size or offset needs them)
};

// Streams arrays into an archive; the file appears (atomically) at close().
class NpzWriter {
 public:
  explicit NpzWriter(std::filesystem::path path, NpzWriteOptions options = {});
  void add(const std::string& name, const NpyArray& array);
  void close();

 private:
  struct Written {
    NpzEntryInfo info;
    bool zip64 = false;
  };
  AtomicFileWriter out_;
  NpzWriteOptions options_;
  std::vector<Written> written_;
  bool closed_ = false;
};

std::map<std::string, NpyArray> readNpz(const std::filesystem::path& path);
void writeNpz(const std::filesystem::path& path, const std::map<std::string, NpyArray>& arrays,
              NpzWriteOptions options = {});

}  // namespace s4d
