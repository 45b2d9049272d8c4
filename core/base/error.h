#pragma once
// Error types of the core. Every error that concerns a file names the file and the problem,
// so the message can go to the user as it is ("path: what is wrong").

#include <stdexcept>
#include <string>

namespace s4d {

// Base of all core errors.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Bad or unreadable input: `file` is the path, `problem` says what is wrong with it.
class FormatError : public Error {
 public:
  FormatError(std::string file, std::string problem)
      : Error(file + ": " + problem), file_(std::move(file)), problem_(std::move(problem)) {}
  const std::string& file() const { return file_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  std::string problem_;
};

// Invalid arguments or options given by a caller (a user's command line, an options struct).
class InvalidArgument : public Error {
 public:
  using Error::Error;
};

// An output file that exists where the caller did not allow overwriting it: the request must
// change (--force, another --out), so the headless commands report it as a usage error.
class OutputExists : public InvalidArgument {
 public:
  explicit OutputExists(const std::string& path)
      : InvalidArgument(path + " exists; pass --force to overwrite it") {}
};

// Thrown by JobContext::throwIfCancelled(); callers treat it as a normal stop, not a failure.
class Cancelled : public Error {
 public:
  Cancelled() : Error("cancelled") {}
};

}  // namespace s4d
