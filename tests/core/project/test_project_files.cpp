// Opening project files that are locked, newer, older, foreign or damaged. Older and newer
// files are written by Python's sqlite3 module, as another tool (or an old build) would.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <iostream>
#include <random>
#include <string>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/project/migrations.h"
#include "core/project/project_paths.h"
#include "core/project/project_store.h"
#include "core/project/undo_stack.h"
#include "test_support.h"

namespace s4d {
namespace {
namespace fs = std::filesystem;

void expectOpenFails(const fs::path& file, const std::string& expectedPart) {
  try {
    ProjectStore store(file);
    FAIL() << "expected FormatError for " << file;
  } catch (const FormatError& e) {
    EXPECT_EQ(e.file(), file.string());
    EXPECT_NE(std::string(e.what()).find(expectedPart), std::string::npos) << e.what();
  }
}

void runPythonOrFail(const std::string& script) {
  const auto r = test::runPython(script);
  ASSERT_EQ(r.exitCode, 0) << r.output;
}

// A project that cannot be written (here a file size limit stands in for a full disk) is not
// left behind: no 0-byte project, no journal, no lock file.
TEST(ProjectFiles, AProjectThatCannotBeWrittenIsNotCreated) {
  test::TempDir dir("project_full");
  const fs::path file = dir.path() / "new.s4dproj";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    signal(SIGXFSZ, SIG_IGN);      // writes past the limit fail with EFBIG instead of a signal
    const rlimit limit{100, 100};  // the lock's pid fits; SQLite's first page does not
    setrlimit(RLIMIT_FSIZE, &limit);
    try {
      ProjectStore store(file);
    } catch (const Error&) {
      _exit(0);
    } catch (...) {
      _exit(2);
    }
    _exit(1);  // created regardless: the limit did not bite
  }
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0) << "opening did not fail with an Error";
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir.path())) left.push_back(e.path().filename());
  EXPECT_TRUE(left.empty()) << left.front();
  ProjectStore store(file);  // and without the limit it is made as usual
  EXPECT_GT(fs::file_size(file), 0u);
}

TEST(ProjectFiles, SecondOpenerInTheSameProcessIsRefused) {
  test::TempDir dir;
  const auto file = dir / "p.s4dproj";
  ProjectStore first(file);
  expectOpenFails(file, "already open");
  expectOpenFails(file, "pid " + std::to_string(::getpid()));
}

TEST(ProjectFiles, OtherProcessHoldingTheProjectIsNamedAndItsDeathFreesTheLock) {
  test::TempDir dir;
  const auto file = dir / "p.s4dproj";
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(ready[0]);
    try {
      ProjectStore store(file);
      [[maybe_unused]] auto n = ::write(ready[1], "r", 1);
      ::pause();  // hold the project until killed
    } catch (...) {
    }
    ::_exit(1);
  }
  ::close(ready[1]);
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  ::close(ready[0]);
  expectOpenFails(file, "another process (pid " + std::to_string(child) + ")");
  EXPECT_EQ(ProjectLock::holderPid(file), child);
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_FALSE(ProjectLock::holderPid(file).has_value());
  ProjectStore store(file);  // the kernel released the dead holder's lock
  EXPECT_EQ(store.integrityCheck(), "ok");
}

TEST(ProjectFiles, NewerSchemaIsRefusedAndFileLeftUntouched) {
  if (!test::pythonWithNumpyAvailable()) GTEST_SKIP() << "no /usr/bin/python3";
  test::TempDir dir;
  const auto file = dir / "p.s4dproj";
  {
    ProjectStore store(file);
    store.put("sync.peak", "lidar/0", "1.5");
  }
  runPythonOrFail("import sqlite3\ndb = sqlite3.connect('" + file.string() +
                  "')\ndb.execute('PRAGMA user_version=99')\ndb.close()\n");
  const auto before = readFileBytes(file);
  expectOpenFails(file, "newer SLOPER4D Studio (project schema version 99");
  EXPECT_EQ(readFileBytes(file), before);
  EXPECT_FALSE(fs::exists(file.string() + ".bak-v99"));
  EXPECT_FALSE(fs::exists(file.string() + "-wal") && fs::file_size(file.string() + "-wal") > 0);
}

TEST(ProjectFiles, OlderSchemaIsBackedUpThenMigrated) {
  if (!test::pythonWithNumpyAvailable()) GTEST_SKIP() << "no /usr/bin/python3";
  test::TempDir dir;
  const auto file = dir / "old.s4dproj";
  // A version-1 project as the first release wrote it, with one undoable edit.
  runPythonOrFail(R"py(import sqlite3, json
db = sqlite3.connect(')py" +
                  file.string() + R"py(')
db.executescript('''
PRAGMA application_id=1395934288;
CREATE TABLE meta(key TEXT PRIMARY KEY NOT NULL, value TEXT NOT NULL) WITHOUT ROWID;
CREATE TABLE annotations(kind TEXT NOT NULL, key TEXT NOT NULL, value TEXT NOT NULL,
  updated_at TEXT NOT NULL, PRIMARY KEY(kind, key)) WITHOUT ROWID;
CREATE TABLE history(seq INTEGER PRIMARY KEY, type TEXT NOT NULL, text TEXT NOT NULL,
  payload TEXT NOT NULL, created_at TEXT NOT NULL);
CREATE TABLE history_state(id INTEGER PRIMARY KEY CHECK(id = 1), applied_seq INTEGER NOT NULL,
  clean_seq INTEGER);
PRAGMA user_version=1;
''')
db.execute("INSERT INTO meta VALUES('sequence_path', '/data/seq007')")
db.execute("INSERT INTO annotations VALUES('sync.peak', 'lidar/0', ?, '2025-01-01T00:00:00.000Z')",
           (json.dumps({'time': 4.5}),))
payload = {'kind': 'sync.peak', 'key': 'lidar/0', 'text': 'Move sync peak',
           'new': {'time': 4.5}, 'old': {'time': 4.0}}
db.execute("INSERT INTO history VALUES(1, 'set_annotation', 'Move sync peak', ?, 'x')",
           (json.dumps(payload),))
db.execute("INSERT INTO history_state VALUES(1, 1, NULL)")
db.commit()
db.close()
)py");
  const auto before = readFileBytes(file);
  {
    ProjectStore store(file);
    EXPECT_EQ(store.schemaVersion(), project_schema::latestVersion());
    ASSERT_TRUE(store.migrationBackup().has_value());
    EXPECT_EQ(*store.migrationBackup(), fs::path(file.string() + ".bak-v1"));
    EXPECT_EQ(store.meta("sequence_path"), "/data/seq007");
    store.putFrameItem("track.box", 1, 1, "[0,0,1,1]");  // the v2 table exists
    UndoStack stack(store);
    ASSERT_TRUE(stack.undo());
    EXPECT_EQ(store.get("sync.peak", "lidar/0"), R"({"time":4.0})");
  }
  // The backup is the old file, still at version 1 with the original value.
  const auto r = test::runPython("import sqlite3\ndb = sqlite3.connect('" + file.string() +
                                 ".bak-v1')\nprint(db.execute('PRAGMA user_version').fetchone()[0],"
                                 " db.execute('SELECT value FROM annotations').fetchone()[0])\n");
  EXPECT_EQ(r.output, "1 {\"time\": 4.5}\n");
  EXPECT_NE(readFileBytes(file), before);
}

TEST(ProjectFiles, ForeignSqliteDatabaseIsRefused) {
  if (!test::pythonWithNumpyAvailable()) GTEST_SKIP() << "no /usr/bin/python3";
  test::TempDir dir;
  const auto file = dir / "other.s4dproj";
  runPythonOrFail("import sqlite3\ndb = sqlite3.connect('" + file.string() +
                  "')\ndb.execute('CREATE TABLE t(x)')\ndb.commit()\n");
  const auto before = readFileBytes(file);
  expectOpenFails(file, "not a SLOPER4D project");
  EXPECT_EQ(readFileBytes(file), before);
}

TEST(ProjectFiles, RandomBytesAreAClearError) {
  test::TempDir dir;
  const auto file = dir / "random.s4dproj";
  std::mt19937 rng(42);
  std::string bytes(16384, '\0');
  for (auto& b : bytes) b = static_cast<char>(rng());
  writeFileAtomic(file, bytes);
  expectOpenFails(file, "not an SQLite project file");
  EXPECT_EQ(readFileText(file), bytes);
}

TEST(ProjectFiles, TruncatedProjectIsAClearError) {
  test::TempDir dir;
  const auto file = dir / "p.s4dproj";
  {
    ProjectStore store(file);
    ProjectStore::Transaction tx(store);
    for (int i = 0; i < 400; ++i)
      store.put("review.item", "item" + std::to_string(i),
                "{\"note\": \"" + std::string(500, 'a' + i % 26) + "\"}");
    tx.commit();
  }
  const auto full = readFileBytes(file);
  ASSERT_GT(full.size(), 100000u);
  for (std::size_t keep :
       {full.size() / 2, full.size() - 4096, std::size_t(4096), std::size_t(50)}) {
    writeFileAtomic(file, std::string_view(reinterpret_cast<const char*>(full.data()), keep));
    try {
      ProjectStore store(file);
      FAIL() << "a project truncated to " << keep << " bytes was accepted";
    } catch (const FormatError& e) {
      EXPECT_EQ(e.file(), file.string());
      std::cout << "truncated to " << keep << ": " << e.what() << "\n";
    }
  }
}

TEST(ProjectFiles, GarbageWalLeftByACrashIsIgnored) {
  test::TempDir dir;
  const auto file = dir / "p.s4dproj";
  {
    ProjectStore store(file);
    store.put("sync.peak", "lidar/0", "2.5");
  }  // closed cleanly: checkpointed, the WAL is gone
  std::mt19937 rng(7);
  std::string garbage(64 * 1024, '\0');
  for (auto& b : garbage) b = static_cast<char>(rng());
  writeFileAtomic(file.string() + "-wal", garbage);
  ProjectStore store(file);
  EXPECT_EQ(store.get("sync.peak", "lidar/0"), "2.5");
  EXPECT_EQ(store.integrityCheck(), "ok");
}

TEST(ProjectFiles, MissingFileWithoutCreateIsAClearError) {
  test::TempDir dir;
  try {
    ProjectOpenOptions options;
    options.createIfMissing = false;
    ProjectStore store(dir / "none.s4dproj", options);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("no such project file"), std::string::npos);
  }
}

}  // namespace
}  // namespace s4d

namespace s4d {
namespace {
TEST(ProjectPaths, CacheDirSitsBesideTheProjectFile) {
  EXPECT_EQ(projectCacheDir("/data/seq001/seq001.s4dproj"),
            std::filesystem::path("/data/seq001/seq001.s4dcache"));
  EXPECT_EQ(projectCacheDir("/data/seq001/seq001.s4dproj", "lod"),
            std::filesystem::path("/data/seq001/seq001.s4dcache/lod"));
  EXPECT_EQ(projectCacheDir("elsewhere/p.s4dproj"), std::filesystem::path("elsewhere/p.s4dcache"));
}
}  // namespace
}  // namespace s4d
