#include "core/base/file_util.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "core/base/error.h"

namespace s4d {
namespace fs = std::filesystem;

namespace {

const char* kindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  return "a special file";
}

}  // namespace

int openRegularFile(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    struct stat st {};
    // A directory opens read-only on Linux; other refusals say what the entry is.
    if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
      throw FormatError(path.string(),
                        std::string("is ") + kindOf(st.st_mode) + ", not a regular file");
    throw FormatError(path.string(), std::string("cannot open: ") + std::strerror(err));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    const mode_t mode = st.st_mode;
    ::close(fd);
    throw FormatError(path.string(), std::string("is ") + kindOf(mode) + ", not a regular file");
  }
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  return fd;
}

void requireRegularFile(const fs::path& path) {
  ::close(openRegularFile(path));
}

std::vector<std::uint8_t> readFileBytes(const fs::path& path) {
  requireRegularFile(path);
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw FormatError(path.string(), std::string("cannot open: ") + std::strerror(errno));
  const auto size = static_cast<std::size_t>(in.tellg());
  std::vector<std::uint8_t> bytes(size);
  in.seekg(0);
  if (size > 0 &&
      !in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size)))
    throw FormatError(path.string(), "read failed");
  return bytes;
}

std::string readFileText(const fs::path& path) {
  const auto bytes = readFileBytes(path);
  return std::string(bytes.begin(), bytes.end());
}

void writeFileAtomic(const fs::path& path, std::string_view data) {
  std::error_code ec;
  if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
  const fs::path tmp = path.string() + ".tmp-" + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    throw FormatError(path.string(), std::string("cannot write: ") + std::strerror(errno));
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string why = std::strerror(errno);
      ::close(fd);
      fs::remove(tmp, ec);
      throw FormatError(path.string(), "write failed: " + why);
    }
    done += static_cast<std::size_t>(n);
  }
  // A full disk may only show at fsync or close: the old file must then stay.
  const bool synced = ::fsync(fd) == 0;
  const std::string syncError = synced ? "" : std::strerror(errno);
  const bool closed = ::close(fd) == 0;
  if (!synced || !closed) {
    fs::remove(tmp, ec);
    throw FormatError(path.string(),
                      "write failed: " + (synced ? std::string(std::strerror(errno)) : syncError));
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw FormatError(path.string(), "cannot replace: " + ec.message());
  }
  syncDirectory(path.has_parent_path() ? path.parent_path() : fs::path("."));
}

void syncDirectory(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

bool isStaleTemporaryName(const std::string& name) {
  std::size_t digits = name.size();
  while (digits > 0 && name[digits - 1] >= '0' && name[digits - 1] <= '9') --digits;
  if (digits == name.size() || name.size() - digits > 9) return false;
  const std::string prefix = name.substr(0, digits);
  const auto endsWith = [&](const char* tag) {
    const std::size_t n = std::strlen(tag);
    return prefix.size() > n && prefix.compare(prefix.size() - n, n, tag) == 0;
  };
  if (!endsWith(".tmp-") && !endsWith(".part-")) return false;
  const long pid = std::stol(name.substr(digits));
  if (pid <= 0) return false;
  // kill(pid, 0) fails with ESRCH only when no such process exists (EPERM: alive, not ours).
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

std::vector<fs::path> removeStaleTemporaries(const fs::path& dir) {
  std::vector<fs::path> removed;
  std::error_code ec;
  fs::directory_iterator it(dir, ec);
  if (ec) return removed;
  for (const auto& entry : it) {
    if (!entry.is_regular_file(ec)) continue;
    if (!isStaleTemporaryName(entry.path().filename().string())) continue;
    if (fs::remove(entry.path(), ec)) removed.push_back(entry.path());
  }
  return removed;
}

}  // namespace s4d
