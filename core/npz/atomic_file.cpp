#include "core/npz/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "core/base/error.h"
#include "core/base/file_util.h"

namespace s4d {

AtomicFileWriter::AtomicFileWriter(std::filesystem::path path) : path_(std::move(path)) {
  std::error_code ec;
  if (path_.has_parent_path()) std::filesystem::create_directories(path_.parent_path(), ec);
  tmp_ = path_;
  tmp_ += ".tmp-" + std::to_string(::getpid());
  file_ = std::fopen(tmp_.c_str(), "wb");
  if (!file_)
    throw FormatError(path_.string(), std::string("cannot create file: ") + std::strerror(errno));
}

AtomicFileWriter::~AtomicFileWriter() {
  if (file_) {
    std::fclose(file_);
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

void AtomicFileWriter::write(const void* data, std::size_t size) {
  if (size == 0) return;
  if (std::fwrite(data, 1, size, file_) != size)
    throw FormatError(path_.string(), std::string("write failed: ") + std::strerror(errno));
  position_ += size;
}

void AtomicFileWriter::patch(std::uint64_t offset, std::string_view data) {
  if (fseeko(file_, static_cast<off_t>(offset), SEEK_SET) != 0 ||
      std::fwrite(data.data(), 1, data.size(), file_) != data.size() ||
      fseeko(file_, 0, SEEK_END) != 0)
    throw FormatError(path_.string(), std::string("write failed: ") + std::strerror(errno));
}

void AtomicFileWriter::commit() {
  bool ok = std::fflush(file_) == 0 && ::fsync(fileno(file_)) == 0;
  ok = (std::fclose(file_) == 0) && ok;
  file_ = nullptr;
  std::error_code ec;
  if (ok) std::filesystem::rename(tmp_, path_, ec);
  if (!ok || ec) {
    std::filesystem::remove(tmp_, ec);
    throw FormatError(path_.string(), "cannot finish writing the file");
  }
  syncDirectory(path_.has_parent_path() ? path_.parent_path() : std::filesystem::path("."));
}

}  // namespace s4d
