// Real crash safety: a forked child edits a project in a loop and reports every edit that
// push() acknowledged; the parent kills it with SIGKILL at a random moment, reopens, and
// checks that every acknowledged edit is there, nothing is half-applied, the history agrees
// with the data, the file is intact, and undo/redo still work. The same project is crashed
// over and over, so recovery after recovery is exercised too.
//
// S4D_CRASH_ITERATIONS=<n> runs more rounds than the default 50.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <random>
#include <set>
#include <string>
#include <thread>

#include "core/base/log.h"
#include "core/project/annotation_commands.h"
#include "core/project/history_table.h"
#include "core/project/macro_command.h"
#include "core/project/project_store.h"
#include "core/project/undo_stack.h"
#include "test_support.h"

namespace s4d {
namespace {

std::string key(std::int64_t i) {
  return "n" + std::to_string(i);
}
std::string value(std::int64_t i) {
  return "{\"i\":" + std::to_string(i) + "}";
}

// Each edit is a macro of two puts: seeing one without the other means half an edit.
std::unique_ptr<Command> edit(std::int64_t i) {
  auto macro = std::make_unique<MacroCommand>("Edit " + std::to_string(i));
  macro->add(std::make_unique<SetAnnotationCommand>("crash", key(i), value(i)));
  macro->add(std::make_unique<SetAnnotationCommand>("crash.pair", key(i), value(i)));
  return macro;
}

[[noreturn]] void childEditLoop(const std::filesystem::path& file, int ackFd) {
  log::setLevel(log::Level::Off);
  try {
    ProjectStore store(file);
    UndoStack stack(store);
    for (std::int64_t i = store.count("crash");; ++i) {
      stack.push(edit(i));
      const std::int64_t acked = i;  // push() returned: the edit is on disk
      if (::write(ackFd, &acked, sizeof(acked)) != sizeof(acked)) ::_exit(3);
    }
  } catch (...) {
    ::_exit(2);
  }
}

// Reads acknowledged numbers until `wanted` arrived or the pipe closed.
int readAcks(int fd, int wanted, std::set<std::int64_t>& acked) {
  int got = 0;
  std::int64_t n;
  while (got < wanted && ::read(fd, &n, sizeof(n)) == sizeof(n)) acked.insert(n), ++got;
  return got;
}

void checkProject(const std::filesystem::path& file, const std::set<std::int64_t>& acked,
                  int round) {
  SCOPED_TRACE("after crash round " + std::to_string(round));
  ProjectStore store(file);
  EXPECT_EQ(store.integrityCheck(), "ok");
  UndoStack stack(store);
  const std::int64_t present = store.count("crash");
  // Every acknowledged edit survived; edits are numbered 0..present-1 without holes.
  if (!acked.empty()) {
    EXPECT_GT(present, *acked.rbegin());
  }
  for (std::int64_t i : acked) EXPECT_EQ(store.get("crash", key(i)), value(i)) << i;
  // Nothing half-applied: both halves of every edit, and one history step per edit.
  EXPECT_EQ(store.count("crash.pair"), present);
  const auto all = store.list("crash");
  for (const auto& e : all) EXPECT_EQ(store.get("crash.pair", e.key), e.value) << e.key;
  EXPECT_EQ(stack.count(), static_cast<std::size_t>(present));
  EXPECT_EQ(stack.index(), stack.count());
  EXPECT_EQ(HistoryTable(store).state().appliedSeq, present);
  // Undo and redo still work on the recovered history.
  if (present > 0) {
    EXPECT_EQ(stack.undoText(), "Edit " + std::to_string(present - 1));
    ASSERT_TRUE(stack.undo());
    EXPECT_FALSE(store.get("crash", key(present - 1)));
    EXPECT_FALSE(store.get("crash.pair", key(present - 1)));
    ASSERT_TRUE(stack.redo());
    EXPECT_EQ(store.get("crash.pair", key(present - 1)), value(present - 1));
  }
}

TEST(CrashSafety, AcknowledgedEditsSurviveSigkill) {
  int rounds = 50;
  if (const char* env = std::getenv("S4D_CRASH_ITERATIONS")) rounds = std::max(1, std::atoi(env));
  const unsigned seed = std::random_device{}();
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937 rng(seed);
  test::TempDir dir("crash");
  const auto file = dir / "crash.s4dproj";
  std::set<std::int64_t> acked;
  int killedMidRun = 0;
  for (int round = 0; round < rounds; ++round) {
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      ::close(fds[0]);
      childEditLoop(file, fds[1]);
    }
    ::close(fds[1]);
    // Wait for 0..6 acknowledged edits, then up to 4 ms more: the kill lands anywhere,
    // from opening the project to the middle of a commit.
    readAcks(fds[0], std::uniform_int_distribution<int>(0, 6)(rng), acked);
    std::this_thread::sleep_for(
        std::chrono::microseconds(std::uniform_int_distribution<int>(0, 4000)(rng)));
    ::kill(child, SIGKILL);
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    readAcks(fds[0], INT32_MAX, acked);  // acks written before the kill
    ::close(fds[0]);
    ASSERT_TRUE(WIFSIGNALED(status))
        << "the child stopped by itself, exit " << (WIFEXITED(status) ? WEXITSTATUS(status) : -1);
    ++killedMidRun;
    checkProject(file, acked, round);
    if (HasFailure()) break;
  }
  EXPECT_EQ(killedMidRun, rounds);
  EXPECT_GT(acked.size(), static_cast<std::size_t>(rounds));  // the children did real work
  std::cout << rounds << " crash rounds, " << acked.size() << " acknowledged edits\n";
}

}  // namespace
}  // namespace s4d
