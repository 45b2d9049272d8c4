#pragma once
// Helpers shared by the core tests: data locations, temporary folders, running Debian's
// python3 (the one with numpy) for cross-checks.

#include <filesystem>
#include <string>

namespace s4d::test {

// ../shared/testdata beside the checkout.
std::filesystem::path sharedTestData();
// A fresh empty folder under the build tree, removed when the object dies.
class TempDir {
 public:
  explicit TempDir(const std::string& tag = "t");
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

struct CommandResult {
  int exitCode = -1;
  std::string output;  // stdout and stderr together
};
// Runs a shell command and captures its output.
CommandResult runCommand(const std::string& command);
// Runs `script` with /usr/bin/python3 (numpy available). The script text is written to a
// temporary file, so it may contain any quotes.
CommandResult runPython(const std::string& script);
bool pythonWithNumpyAvailable();
// The LeakSanitizer library this test runs with preloaded (the GUI tests' leak check), or ""
// when it runs without. Children of the test do not inherit the preload.
std::string leakCheckPreload();

}  // namespace s4d::test
