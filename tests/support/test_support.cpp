#include "test_support.h"

#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>

namespace s4d::test {
namespace fs = std::filesystem;

// The GUI tests run with LeakSanitizer preloaded (tests/widgets/CMakeLists.txt). The programs
// a test starts (Python with numpy, the studio) are not what that check is for: they do not
// inherit the preload.
const std::string kLeakCheckPreload = [] {
  const char* preload = std::getenv("LD_PRELOAD");
  if (!preload || !std::strstr(preload, "liblsan")) return std::string();
  std::string library = preload;
  ::unsetenv("LD_PRELOAD");
  return library;
}();

std::string leakCheckPreload() {
  return kLeakCheckPreload;
}

fs::path sharedTestData() {
  return fs::path(S4D_TESTDATA_DIR);
}

TempDir::TempDir(const std::string& tag) {
  static std::atomic<int> counter{0};
  std::random_device rd;
  path_ = fs::path(S4D_TEST_TMP_DIR) /
          (tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + "-" +
           std::to_string(rd() % 100000));
  fs::remove_all(path_);
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  if (!std::getenv("S4D_KEEP_TEST_FILES")) fs::remove_all(path_, ec);
}

CommandResult runCommand(const std::string& command) {
  CommandResult r;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int status = ::pclose(pipe);
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

CommandResult runPython(const std::string& script) {
  TempDir dir("py");
  const fs::path file = dir / "script.py";
  {
    std::ofstream out(file);
    out << script;
  }
  return runCommand(std::string(S4D_PYTHON) + " " + file.string());
}

bool pythonWithNumpyAvailable() {
  return runCommand(std::string(S4D_PYTHON) + " -c 'import numpy'").exitCode == 0;
}

}  // namespace s4d::test
