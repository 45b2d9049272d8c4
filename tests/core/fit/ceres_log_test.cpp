// Ceres' glog messages reach the studio's log and nothing else: no line on stderr of glog's
// own (a failed evaluation dumps every residual block's Jacobian there), the first line of a
// warning at warning level and its whole text at debug level.

#include <gtest/gtest.h>
#include <glog/logging.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

#include "core/base/log.h"
#include "core/fit/ceres_log.h"

namespace s4d::fit {
namespace {

struct Captured {
  std::vector<std::pair<log::Level, std::string>> lines;
};

void capture(log::Level level, const std::string& message, void* user) {
  static_cast<Captured*>(user)->lines.emplace_back(level, message);
}

// What `emit` writes to file descriptor 2.
template <class F>
std::string stderrOf(F emit) {
  std::fflush(stderr);
  char name[] = "/tmp/s4d-stderr-XXXXXX";
  const int fd = mkstemp(name);
  const int saved = dup(2);
  dup2(fd, 2);
  emit();
  std::fflush(stderr);
  dup2(saved, 2);
  close(saved);
  std::string text;
  char buf[4096];
  lseek(fd, 0, SEEK_SET);
  for (ssize_t n; (n = read(fd, buf, sizeof buf)) > 0;) text.append(buf, std::size_t(n));
  close(fd);
  unlink(name);
  return text;
}

TEST(CeresLog, GlogWritesNothingToStderrOfItsOwn) {
  routeCeresLogToStudioLog();
  const log::Level before = log::level();
  log::setLevel(log::Level::Off);  // the studio's log writes nothing either
  const std::string err = stderrOf([] {
    LOG(WARNING) << "\nError in evaluating the ResidualBlock.\n" << std::string(5000, 'x');
    LOG(ERROR) << "Terminating: Residual and Jacobian evaluation failed.";
  });
  log::setLevel(before);
  EXPECT_EQ(err, "");
}

TEST(CeresLog, WarningsReachTheStudioLogShortWithTheWholeTextAtDebug) {
  routeCeresLogToStudioLog();
  Captured got;
  const log::Level before = log::level();
  log::setLevel(log::Level::Debug);
  log::setSink(&capture, &got);
  const std::string err = stderrOf([] {
    LOG(WARNING) << "\nError in evaluating the ResidualBlock.\nResiduals: 1 2 nan";
  });
  log::setSink(nullptr, nullptr);
  log::setLevel(before);
  ASSERT_EQ(got.lines.size(), 2u);
  EXPECT_EQ(got.lines[0].first, log::Level::Warning);
  EXPECT_NE(got.lines[0].second.find("Error in evaluating the ResidualBlock. [...]"),
            std::string::npos)
      << got.lines[0].second;
  EXPECT_EQ(got.lines[0].second.find("Residuals"), std::string::npos);
  EXPECT_EQ(got.lines[1].first, log::Level::Debug);
  EXPECT_NE(got.lines[1].second.find("Residuals: 1 2 nan"), std::string::npos);
  // The studio's own log line is all stderr shows.
  EXPECT_EQ(err.find("WARNING"), std::string::npos) << err;
  EXPECT_NE(err.find("[warning] ceres"), std::string::npos) << err;
}

}  // namespace
}  // namespace s4d::fit
