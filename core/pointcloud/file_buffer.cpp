#include "core/pointcloud/file_buffer.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/base/limits.h"

namespace s4d {

int openForReading(const std::filesystem::path& path) {
  return openRegularFile(path);
}

void closeFile(int fd) {
  ::close(fd);
}

std::size_t regularFileSize(const std::filesystem::path& path, int fd) {
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode))
    throw FormatError(path.string(), "not a regular file");
  const auto size = static_cast<std::size_t>(st.st_size);
  limits::checkAllocation(path.string(), size, 1, "file size");
  return size;
}

std::size_t readAll(const std::filesystem::path& path, int fd, std::uint8_t* out,
                    std::size_t size) {
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::read(fd, out + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0)
      throw FormatError(path.string(), std::string("read failed: ") + std::strerror(errno));
    if (n == 0) break;  // file shrank while reading
    done += static_cast<std::size_t>(n);
  }
  return done;
}

FileBuffer readFileBuffer(const std::filesystem::path& path) {
  const int fd = openForReading(path);
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  FileBuffer buf;
  const std::size_t size = regularFileSize(path, fd);
  buf.data.reset(new std::uint8_t[size == 0 ? 1 : size]);
  buf.size = readAll(path, fd, buf.data.get(), size);
  return buf;
}

}  // namespace s4d
