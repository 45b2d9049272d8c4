#include "core/project/project_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "core/base/error.h"

namespace s4d {

namespace {
std::optional<long> readPid(int fd) {
  char buf[32] = {};
  const ssize_t n = ::pread(fd, buf, sizeof(buf) - 1, 0);
  if (n <= 0) return std::nullopt;
  char* end = nullptr;
  const long pid = std::strtol(buf, &end, 10);
  if (end == buf || pid <= 0) return std::nullopt;
  return pid;
}
}  // namespace

std::filesystem::path ProjectLock::lockFileFor(const std::filesystem::path& projectFile) {
  return std::filesystem::path(projectFile.string() + ".lock");
}

ProjectLock::ProjectLock(const std::filesystem::path& projectFile) {
  const auto lockFile = lockFileFor(projectFile);
  fd_ = ::open(lockFile.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw FormatError(projectFile.string(), "cannot create the lock file " + lockFile.string() +
                                                ": " + std::strerror(errno));
  int rc;
  do rc = ::flock(fd_, LOCK_EX | LOCK_NB);
  while (rc != 0 && errno == EINTR);
  if (rc != 0) {
    const int err = errno;
    const auto pid = readPid(fd_);
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK) {
      std::string who = pid ? " (pid " + std::to_string(*pid) + ")" : std::string();
      if (pid && *pid == ::getpid()) who = " (this process, pid " + std::to_string(*pid) + ")";
      throw FormatError(projectFile.string(), "the project is already open in another process" +
                                                  who + "; close it there first");
    }
    throw FormatError(projectFile.string(), std::string("cannot lock: ") + std::strerror(err));
  }
  // We own it: record our pid for whoever is refused next.
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const ssize_t n = ::pwrite(fd_, pid.data(), pid.size(), 0);
  }
}

ProjectLock::~ProjectLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the descriptor releases the flock
}

ProjectLock::ProjectLock(ProjectLock&& other) noexcept : fd_(other.fd_) {
  other.fd_ = -1;
}

ProjectLock& ProjectLock::operator=(ProjectLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

std::optional<long> ProjectLock::holderPid(const std::filesystem::path& projectFile) {
  const int fd = ::open(lockFileFor(projectFile).c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  std::optional<long> pid;
  if (::flock(fd, LOCK_SH | LOCK_NB) == 0) {
    ::flock(fd, LOCK_UN);  // nobody holds it
  } else {
    pid = readPid(fd);
  }
  ::close(fd);
  return pid;
}

}  // namespace s4d
