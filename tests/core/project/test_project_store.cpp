// ProjectStore: annotations, per-frame items, meta, transactions, pragmas, and a Python
// (sqlite3 + json) cross-check that the file is plain, readable SQLite.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/base/error.h"
#include "core/project/migrations.h"
#include "core/project/project_store.h"
#include "test_support.h"

namespace s4d {
namespace {

TEST(ProjectStore, DefaultPathIsNamedAfterTheSequenceFolder) {
  EXPECT_EQ(ProjectStore::defaultPath("/data/seq003_street"),
            std::filesystem::path("/data/seq003_street/seq003_street.s4dproj"));
  EXPECT_EQ(ProjectStore::defaultPath("/data/seq003_street/"),
            std::filesystem::path("/data/seq003_street/seq003_street.s4dproj"));
}

TEST(ProjectStore, CreatesWalProjectWithFullSyncAndForeignKeys) {
  test::TempDir dir;
  ProjectStore store(dir / "seq/seq.s4dproj", {.sequencePath = "/data/seq"});
  EXPECT_EQ(store.pragma("journal_mode"), "wal");
  EXPECT_EQ(store.pragma("synchronous"), "2");  // FULL
  EXPECT_EQ(store.pragma("foreign_keys"), "1");
  EXPECT_EQ(store.schemaVersion(), project_schema::latestVersion());
  EXPECT_EQ(store.pragma("application_id"), std::to_string(project_schema::kApplicationId));
  EXPECT_EQ(store.meta("sequence_path"), "/data/seq");
  EXPECT_TRUE(store.meta("created_at").has_value());
  EXPECT_TRUE(store.meta("app_version").has_value());
  EXPECT_EQ(store.integrityCheck(), "ok");
  EXPECT_THROW(store.pragma("user_version; DROP TABLE meta"), InvalidArgument);
}

TEST(ProjectStore, AnnotationsPutGetEraseListAndPersist) {
  test::TempDir dir;
  const auto file = dir / "p.s4dproj";
  {
    ProjectStore store(file);
    EXPECT_FALSE(store.get("sync.peak", "lidar/0"));
    store.put("sync.peak", "lidar/0", R"({ "time" : 12.5 })");
    store.put("sync.peak", "lidar/1", R"({"time": 30.25})");
    store.put("sync.peak", "mocap/0", R"({"time": 3.0})");
    store.put("calib.ground", "ground", R"({"normal": [0, 0, 1], "d": -0.5})");
    EXPECT_EQ(store.get("sync.peak", "lidar/0"), R"({"time":12.5})");  // normalised
    store.put("sync.peak", "lidar/0", R"({"time": 13})");              // overwrite
    EXPECT_EQ(store.get("sync.peak", "lidar/0"), R"({"time":13})");
    EXPECT_EQ(store.count("sync.peak"), 3);
    const auto lidar = store.list("sync.peak", "lidar/");
    ASSERT_EQ(lidar.size(), 2u);
    EXPECT_EQ(lidar[0].key, "lidar/0");
    EXPECT_EQ(lidar[1].key, "lidar/1");
    EXPECT_EQ(lidar[1].value, R"({"time":30.25})");
    EXPECT_FALSE(lidar[1].updatedAt.empty());
    EXPECT_EQ(store.list("sync.peak").size(), 3u);
    EXPECT_EQ(store.kinds(), (std::vector<std::string>{"calib.ground", "sync.peak"}));
    EXPECT_TRUE(store.erase("sync.peak", "mocap/0"));
    EXPECT_FALSE(store.erase("sync.peak", "mocap/0"));
    // JSON null is a value, not an absence.
    store.put("review.item", "x", "null");
    EXPECT_EQ(store.get("review.item", "x"), "null");
  }
  ProjectStore again(file);
  EXPECT_EQ(again.get("sync.peak", "lidar/0"), R"({"time":13})");
  EXPECT_EQ(again.count("sync.peak"), 2);
  EXPECT_FALSE(again.get("sync.peak", "mocap/0"));
}

TEST(ProjectStore, RefusesInvalidJsonValues) {
  test::TempDir dir;
  ProjectStore store(dir / "p.s4dproj");
  EXPECT_THROW(store.put("k", "a", R"({"time": NaN})"), InvalidArgument);
  EXPECT_THROW(store.put("k", "a", R"({"time": 1)"), InvalidArgument);
  EXPECT_THROW(store.put("k", "a", ""), InvalidArgument);
  EXPECT_THROW(store.putFrameItem("track.box", 1, 2, "[1, 2,"), InvalidArgument);
  EXPECT_EQ(store.count("k"), 0);
}

TEST(ProjectStore, FrameItemsByTrackRangeAndByFrame) {
  test::TempDir dir;
  ProjectStore store(dir / "p.s4dproj");
  for (int track = 1; track <= 3; ++track)
    for (int frame = 0; frame < 10; ++frame)
      store.putFrameItem(
          "track.box", track, frame,
          "{\"box\": [" + std::to_string(frame) + ", 0, 10, " + std::to_string(track) + "]}");
  store.putFrameItem("track.keypoints", 1, 4, "{}");
  const auto range = store.trackItems("track.box", 2, 3, 6);
  ASSERT_EQ(range.size(), 4u);
  EXPECT_EQ(range.front().frame, 3);
  EXPECT_EQ(range.back().frame, 6);
  EXPECT_EQ(range[1].value, R"({"box":[4,0,10,2]})");
  EXPECT_EQ(store.trackItems("track.box", 2).size(), 10u);
  const auto at5 = store.frameItems("track.box", 5);
  ASSERT_EQ(at5.size(), 3u);
  EXPECT_EQ(at5[2].track, 3);
  EXPECT_EQ(store.tracks("track.box"), (std::vector<std::int64_t>{1, 2, 3}));
  EXPECT_TRUE(store.eraseFrameItem("track.box", 2, 5));
  EXPECT_FALSE(store.getFrameItem("track.box", 2, 5));
  EXPECT_EQ(store.frameItems("track.box", 5).size(), 2u);
  EXPECT_EQ(store.getFrameItem("track.keypoints", 1, 4), "{}");
}

TEST(ProjectStore, TransactionsRollBackUnlessCommittedAndNest) {
  test::TempDir dir;
  ProjectStore store(dir / "p.s4dproj");
  {
    ProjectStore::Transaction tx(store);
    store.put("k", "a", "1");
  }  // no commit
  EXPECT_FALSE(store.get("k", "a"));
  {
    ProjectStore::Transaction outer(store);
    store.put("k", "a", "1");
    {
      ProjectStore::Transaction inner(store);
      store.put("k", "b", "2");
    }  // inner rolled back only
    {
      ProjectStore::Transaction inner(store);
      store.put("k", "c", "3");
      inner.commit();
    }
    outer.commit();
  }
  EXPECT_EQ(store.get("k", "a"), "1");
  EXPECT_FALSE(store.get("k", "b"));
  EXPECT_EQ(store.get("k", "c"), "3");
}

TEST(ProjectStore, ChangeListenerHearsOnlyCommittedChanges) {
  test::TempDir dir;
  ProjectStore store(dir / "p.s4dproj");
  std::vector<std::string> heard;
  store.setChangeListener([&](const StoreChange& c) { heard.push_back(c.kind + "/" + c.key); });
  store.put("k", "a", "1");
  {
    ProjectStore::Transaction tx(store);
    store.put("k", "rolled", "1");
  }
  {
    ProjectStore::Transaction tx(store);
    store.put("k", "b", "1");
    EXPECT_EQ(heard.size(), 1u);  // not before the commit
    store.putFrameItem("track.box", 7, 9, "[]");
    tx.commit();
  }
  EXPECT_EQ(heard, (std::vector<std::string>{"k/a", "k/b", "track.box/"}));
}

TEST(ProjectStore, FileIsPlainSqliteThatPythonReads) {
  if (!test::pythonWithNumpyAvailable()) GTEST_SKIP() << "no /usr/bin/python3";
  test::TempDir dir;
  const auto file = dir / "p.s4dproj";
  {
    ProjectStore store(file);
    store.put("calib.intrinsics", "camera", R"({"fx": 1000.5, "fy": 999.25, "dist": [0.1, -0.2]})");
    store.putFrameItem("track.box", 4, 120, R"({"box": [1.5, 2.5, 30, 40]})");
  }
  const auto r = test::runPython(
      "import sqlite3, json\n"
      "db = sqlite3.connect('" +
      file.string() +
      "')\n"
      "print(db.execute('PRAGMA journal_mode').fetchone()[0])\n"
      "v = json.loads(db.execute(\"SELECT value FROM annotations WHERE kind='calib.intrinsics'\")"
      ".fetchone()[0])\n"
      "print(v['fx'] + v['fy'], v['dist'][1])\n"
      "b = json.loads(db.execute('SELECT value FROM frame_items WHERE track=4 AND frame=120')"
      ".fetchone()[0])\n"
      "print(sum(b['box']))\n");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(r.output, "wal\n1999.75 -0.2\n74.0\n");
}

}  // namespace
}  // namespace s4d
