#include "core/pointcloud/file_buffer.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "core/base/error.h"
#include "core/base/limits.h"

namespace s4d {

FileBuffer readFileBuffer(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw FormatError(path.string(), std::string("cannot open: ") + std::strerror(errno));
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode))
    throw FormatError(path.string(), "not a regular file");
  FileBuffer buf;
  buf.size = static_cast<std::size_t>(st.st_size);
  limits::checkAllocation(path.string(), buf.size, 1, "file size");
  buf.data.reset(new std::uint8_t[buf.size == 0 ? 1 : buf.size]);
  std::size_t done = 0;
  while (done < buf.size) {
    const ssize_t n = ::read(fd, buf.data.get() + done, buf.size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0)
      throw FormatError(path.string(), std::string("read failed: ") + std::strerror(errno));
    if (n == 0) break;  // file shrank while reading
    done += static_cast<std::size_t>(n);
  }
  buf.size = done;
  return buf;
}

}  // namespace s4d
