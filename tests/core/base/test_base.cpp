#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/base/job.h"
#include "core/base/limits.h"
#include "core/base/log.h"
#include "test_support.h"

using namespace s4d;

TEST(FileUtil, AtomicWriteReplacesWholeFileAndLeavesNoTemporary) {
  test::TempDir dir;
  const auto file = dir / "sub/out.txt";
  writeFileAtomic(file, "first");
  writeFileAtomic(file, "second version");
  EXPECT_EQ(readFileText(file), "second version");
  int entries = 0;
  for (auto& e : std::filesystem::directory_iterator(file.parent_path())) (void)e, ++entries;
  EXPECT_EQ(entries, 1);
}

TEST(FileUtil, StaleTemporariesAreThoseOfDeadWriters) {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);  // reaped: no process has this pid now
  const std::string dead = std::to_string(child);
  const std::string alive = std::to_string(::getpid());
  EXPECT_TRUE(isStaleTemporaryName("a.pkl.tmp-" + dead));
  EXPECT_TRUE(isStaleTemporaryName("v.mp4.part-" + dead));
  EXPECT_FALSE(isStaleTemporaryName("a.pkl.tmp-" + alive));  // a live writer's
  EXPECT_FALSE(isStaleTemporaryName("a.pkl.tmp-"));
  EXPECT_FALSE(isStaleTemporaryName(".tmp-" + dead));         // no file name before it
  EXPECT_FALSE(isStaleTemporaryName("a.pkl.tmpx" + dead));
  EXPECT_FALSE(isStaleTemporaryName("frame_" + dead + ".pcd"));
  EXPECT_FALSE(isStaleTemporaryName("a.tmp-12345678901234"));  // not a pid

  test::TempDir dir;
  writeFileAtomic(dir / "keep.txt", "mine");
  writeFileAtomic(dir / ("keep.txt.tmp-" + dead), "half");
  writeFileAtomic(dir / ("keep.txt.tmp-" + alive), "in progress");
  std::filesystem::create_directories(dir / ("sub.tmp-" + dead));  // folders are left alone
  const auto removed = removeStaleTemporaries(dir.path());
  ASSERT_EQ(removed.size(), 1u);
  EXPECT_EQ(removed[0].filename().string(), "keep.txt.tmp-" + dead);
  EXPECT_TRUE(std::filesystem::exists(dir / ("keep.txt.tmp-" + alive)));
  EXPECT_TRUE(std::filesystem::exists(dir / "keep.txt"));
  EXPECT_TRUE(removeStaleTemporaries(dir / "missing").empty());
}

TEST(FileUtil, MissingFileErrorNamesTheFile) {
  try {
    readFileBytes("/nonexistent/dir/x.bin");
    FAIL() << "expected FormatError";
  } catch (const FormatError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/dir/x.bin");
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/x.bin"), std::string::npos);
  }
}

TEST(Limits, RefusesHugeAllocationsBeforeAllocating) {
  EXPECT_THROW(limits::checkAllocation("f.pcd", 1ull << 40, 16, "points"), FormatError);
  EXPECT_THROW(limits::checkAllocation("f.pcd", 1000, 16, "points", 100), FormatError);
  EXPECT_NO_THROW(limits::checkAllocation("f.pcd", 1000, 16, "points", 16000));
}

TEST(Job, SubContextMapsProgressAndForwardsCancel) {
  struct Recorder : JobContext {
    double last = -1;
    bool cancel = false;
    void reportProgress(double f, std::string_view) override { last = f; }
    bool isCancelled() const override { return cancel; }
  } parent;
  SubJobContext sub(parent, 0.5, 1.0);
  sub.reportProgress(0.5, "half");
  EXPECT_DOUBLE_EQ(parent.last, 0.75);
  EXPECT_NO_THROW(sub.throwIfCancelled());
  parent.cancel = true;
  EXPECT_THROW(sub.throwIfCancelled(), Cancelled);
}

TEST(Log, ParsesLevelsAndRejectsUnknown) {
  EXPECT_EQ(log::parseLevel("debug"), log::Level::Debug);
  EXPECT_EQ(log::parseLevel("error"), log::Level::Error);
  EXPECT_THROW(log::parseLevel("loud"), InvalidArgument);
}

TEST(Log, WritesToFileAndSink) {
  test::TempDir dir;
  const auto file = dir / "log/studio.log";
  ASSERT_TRUE(log::openFile(file.string()));
  static std::string seen;
  log::setSink([](log::Level, const std::string& m, void*) { seen = m; }, nullptr);
  log::warning("value ", 42);
  log::setSink(nullptr, nullptr);
  log::closeFile();
  EXPECT_EQ(seen, "value 42");
  EXPECT_NE(readFileText(file).find("[warning] value 42"), std::string::npos);
}

TEST(FileUtil, DirectoryIsRefusedByName) {
  test::TempDir dir;
  EXPECT_THROW(readFileBytes(dir.path()), FormatError);
}
