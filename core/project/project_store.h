#pragma once
// The project: one SQLite file per sequence holding every annotation, written through at
// once (there is no "save"). Opening takes an exclusive lock (ProjectLock), checks and
// migrates the schema (migrations.h) and sets WAL + synchronous=FULL, so an edit that
// returned has reached the disk and survives kill -9 or power loss.
//
// Values are JSON text: put() validates and normalises it; callers build and read it with
// their JSON library of choice (nlohmann::json in .cpp files). Raw input files are never
// touched; the project only refers to them.
//
// Not thread-safe: the GUI thread owns the store (workers read their own snapshots).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/project/project_lock.h"

namespace s4d {

namespace sql {
class Database;
}

struct ProjectOpenOptions {
  bool createIfMissing = true;
  // Stored in meta as "sequence_path" when not empty.
  std::string sequencePath;
  // Run PRAGMA quick_check on open and refuse a damaged file (cheap for project sizes).
  bool verifyOnOpen = true;
};

struct AnnotationEntry {
  std::string key;
  std::string value;  // JSON text
  std::string updatedAt;
};

struct FrameItem {
  std::int64_t track = 0;
  std::int64_t frame = 0;
  std::string value;  // JSON text
};

// What changed; delivered after the enclosing transaction commits (never for rolled-back
// work), so a view can refresh exactly what it shows.
struct StoreChange {
  enum class Table { Annotation, FrameItem, Meta } table = Table::Annotation;
  std::string kind;  // annotation / frame-item kind, or the meta key
  std::string key;   // annotation key (empty for frame items)
  std::int64_t track = 0, frame = 0;
};

class ProjectStore {
 public:
  // "<sequenceDir>/<name of sequenceDir>.s4dproj".
  static std::filesystem::path defaultPath(const std::filesystem::path& sequenceDir);

  // Throws FormatError(file, ...) when the file is locked by another process, damaged, not
  // a project, or of a newer schema (then the file is left untouched).
  explicit ProjectStore(const std::filesystem::path& file, const ProjectOpenOptions& options = {});
  ~ProjectStore();
  ProjectStore(const ProjectStore&) = delete;
  ProjectStore& operator=(const ProjectStore&) = delete;

  const std::filesystem::path& file() const { return file_; }
  int schemaVersion() const;
  // Set when opening migrated an older file: the backup copy written first.
  const std::optional<std::filesystem::path>& migrationBackup() const { return backup_; }

  // --- Generic annotations: (kind, key) -> JSON value.
  std::optional<std::string> get(std::string_view kind, std::string_view key);
  // Throws InvalidArgument when `jsonValue` is not valid JSON (NaN, truncated, ...).
  void put(std::string_view kind, std::string_view key, std::string_view jsonValue);
  // Returns whether the entry existed.
  bool erase(std::string_view kind, std::string_view key);
  // Sorted by key; only keys starting with `keyPrefix` when it is not empty.
  std::vector<AnnotationEntry> list(std::string_view kind, std::string_view keyPrefix = {});
  std::vector<std::string> kinds();
  std::int64_t count(std::string_view kind);

  // --- Per-frame items: (kind, track, frame) -> JSON value.
  std::optional<std::string> getFrameItem(std::string_view kind, std::int64_t track,
                                          std::int64_t frame);
  void putFrameItem(std::string_view kind, std::int64_t track, std::int64_t frame,
                    std::string_view jsonValue);
  bool eraseFrameItem(std::string_view kind, std::int64_t track, std::int64_t frame);
  // Items of one track with firstFrame <= frame <= lastFrame, by frame.
  std::vector<FrameItem> trackItems(std::string_view kind, std::int64_t track,
                                    std::int64_t firstFrame = INT64_MIN,
                                    std::int64_t lastFrame = INT64_MAX);
  // Items of every track at one frame, by track.
  std::vector<FrameItem> frameItems(std::string_view kind, std::int64_t frame);
  std::vector<std::int64_t> tracks(std::string_view kind);

  // --- Meta (plain text values).
  std::optional<std::string> meta(std::string_view key);
  void setMeta(std::string_view key, std::string_view value);

  // --- Transactions. Nest freely (inner ones are savepoints). Writes outside a transaction
  // commit one by one. The destructor rolls back unless commit() was called.
  class Transaction {
   public:
    explicit Transaction(ProjectStore& store);
    ~Transaction();
    Transaction(const Transaction&) = delete;
    Transaction& operator=(const Transaction&) = delete;
    void commit();

   private:
    ProjectStore& store_;
    int depth_;
    std::size_t changesMark_;
    bool done_ = false;
  };

  void setChangeListener(std::function<void(const StoreChange&)> listener);

  // "ok" or SQLite's list of problems.
  std::string integrityCheck();
  // Current value of a PRAGMA (journal_mode, synchronous, foreign_keys, ...), as text.
  std::string pragma(std::string_view name);
  // For this module's own classes (history table): the connection.
  sql::Database& database() { return *db_; }

 private:
  void openOrCreate(const ProjectOpenOptions& options, bool existed);
  void migrateFrom(int version);
  void noteChange(StoreChange change);
  void flushChanges();

  std::filesystem::path file_;
  ProjectLock lock_;
  std::unique_ptr<sql::Database> db_;
  std::optional<std::filesystem::path> backup_;
  int txDepth_ = 0;
  std::vector<StoreChange> pendingChanges_;
  std::function<void(const StoreChange&)> listener_;
};

}  // namespace s4d
