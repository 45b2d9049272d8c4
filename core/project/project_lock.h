#pragma once
// Exclusive, crash-proof ownership of a project file between processes.
//
// The lock is an flock() on "<project>.lock", which the kernel releases when the holder
// exits in any way (kill -9 included), so a stale lock can never block the user. The
// holder writes its pid into the file so a refused opener can say who has the project.
// The lock file is never deleted: deleting it would let two processes lock two different
// inodes of the same name.

#include <filesystem>
#include <optional>
#include <string>

namespace s4d {

class ProjectLock {
 public:
  // Takes the lock or throws FormatError(project, "is already open in another process
  // (pid N)"). Locks are per open file, so a second opener in the same process is refused
  // as well.
  explicit ProjectLock(const std::filesystem::path& projectFile);
  ~ProjectLock();
  ProjectLock(ProjectLock&& other) noexcept;
  ProjectLock& operator=(ProjectLock&& other) noexcept;
  ProjectLock(const ProjectLock&) = delete;
  ProjectLock& operator=(const ProjectLock&) = delete;

  static std::filesystem::path lockFileFor(const std::filesystem::path& projectFile);
  // The pid written by the current holder, if any process holds the lock now.
  static std::optional<long> holderPid(const std::filesystem::path& projectFile);

 private:
  int fd_ = -1;
};

}  // namespace s4d
