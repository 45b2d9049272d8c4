#pragma once
// Schema of a project file (.s4dproj, SQLite in WAL mode) and its ordered migrations.
//
// PRAGMA application_id = 0x53344450 ("S4DP") marks the file as a project;
// PRAGMA user_version = the schema version below.
//
// Version 1
//   meta(key TEXT PK, value TEXT)                 sequence_path, created_at, opened_at,
//                                                 app_version, created_by_version
//   annotations(kind, key, value, updated_at)     PK (kind, key); value = JSON text.
//                                                 The generic store of every annotation
//                                                 (see annotation_kinds.h for the kinds).
//   history(seq INTEGER PK, type, text, payload, created_at)
//                                                 the undo stack, oldest first; type names a
//                                                 command in the CommandRegistry, payload is
//                                                 its JSON; text is the UI label.
//   history_state(id = 1, applied_seq, clean_seq) entries with seq <= applied_seq are
//                                                 applied, the rest form the redo branch;
//                                                 clean_seq NULL = clean state unreachable.
// Version 2
//   frame_items(kind, track, frame, value, updated_at)
//                                                 PK (kind, track, frame); per-frame items
//                                                 (track boxes, keypoint edits) with an index
//                                                 on (kind, frame) for "everything at frame f".
//
// Times are ISO-8601 UTC text ("2026-12-13T02:03:04.567Z"). A migration is SQL that takes
// the previous version to its own; all pending ones run in one transaction after a backup
// copy "<file>.bak-v<old>" is written.

#include <cstdint>
#include <vector>

namespace s4d::project_schema {

inline constexpr std::int32_t kApplicationId = 0x53344450;  // "S4DP"

struct Migration {
  int toVersion;            // user_version after this step
  const char* description;  // for the log
  const char* sql;
};

// In order, versions 1, 2, ... without gaps.
const std::vector<Migration>& migrations();
int latestVersion();

}  // namespace s4d::project_schema
