#include "core/project/migrations.h"

namespace s4d::project_schema {

namespace {
const char* const kVersion1 = R"sql(
CREATE TABLE meta(
  key   TEXT PRIMARY KEY NOT NULL,
  value TEXT NOT NULL
) WITHOUT ROWID;
CREATE TABLE annotations(
  kind       TEXT NOT NULL,
  key        TEXT NOT NULL,
  value      TEXT NOT NULL,
  updated_at TEXT NOT NULL,
  PRIMARY KEY(kind, key)
) WITHOUT ROWID;
CREATE TABLE history(
  seq        INTEGER PRIMARY KEY,
  type       TEXT NOT NULL,
  text       TEXT NOT NULL,
  payload    TEXT NOT NULL,
  created_at TEXT NOT NULL
);
CREATE TABLE history_state(
  id          INTEGER PRIMARY KEY CHECK(id = 1),
  applied_seq INTEGER NOT NULL,
  clean_seq   INTEGER
);
INSERT INTO history_state(id, applied_seq, clean_seq) VALUES(1, 0, 0);
)sql";

const char* const kVersion2 = R"sql(
CREATE TABLE frame_items(
  kind       TEXT NOT NULL,
  track      INTEGER NOT NULL,
  frame      INTEGER NOT NULL,
  value      TEXT NOT NULL,
  updated_at TEXT NOT NULL,
  PRIMARY KEY(kind, track, frame)
) WITHOUT ROWID;
CREATE INDEX frame_items_by_frame ON frame_items(kind, frame);
)sql";
}  // namespace

const std::vector<Migration>& migrations() {
  static const std::vector<Migration> all = {
      {1, "annotations, meta and undo history", kVersion1},
      {2, "per-frame items (track boxes, keypoint edits)", kVersion2},
  };
  return all;
}

int latestVersion() {
  return migrations().back().toVersion;
}

}  // namespace s4d::project_schema
