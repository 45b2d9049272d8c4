#include "core/project/project_store.h"

#include <nlohmann/json.hpp>

#include <cctype>
#include <system_error>

#include "core/base/error.h"
#include "core/base/log.h"
#include "core/base/version.h"
#include "core/project/migrations.h"
#include "core/project/sqlite_db.h"

namespace s4d {
namespace fs = std::filesystem;

namespace {
constexpr const char* kNow = "strftime('%Y-%m-%dT%H:%M:%fZ','now')";

// Made absolute, with its folder created, before the lock file is put beside it.
fs::path prepareLocation(const fs::path& file, const ProjectOpenOptions& options) {
  if (file.empty()) throw InvalidArgument("project file path is empty");
  const fs::path absolute = fs::absolute(file).lexically_normal();
  std::error_code ec;
  if (options.createIfMissing && absolute.has_parent_path())
    fs::create_directories(absolute.parent_path(), ec);
  if (!options.createIfMissing && !fs::exists(absolute, ec))
    throw FormatError(absolute.string(), "no such project file");
  return absolute;
}

fs::path uniqueBackupPath(const fs::path& file, int version) {
  const std::string base = file.string() + ".bak-v" + std::to_string(version);
  fs::path candidate = base;
  std::error_code ec;
  for (int i = 1; fs::exists(candidate, ec); ++i) candidate = base + "." + std::to_string(i);
  return candidate;
}

std::string quoted(const fs::path& p) {
  std::string out = "'";
  for (char c : p.string()) out += (c == '\'') ? std::string("''") : std::string(1, c);
  return out + "'";
}
}  // namespace

fs::path ProjectStore::defaultPath(const fs::path& sequenceDir) {
  const fs::path dir = sequenceDir.lexically_normal();
  std::string name = dir.filename().string();
  if (name.empty()) name = dir.parent_path().filename().string();
  if (name.empty())
    throw InvalidArgument("cannot name a project for folder '" + dir.string() + "'");
  return dir / (name + ".s4dproj");
}

ProjectStore::ProjectStore(const fs::path& file, const ProjectOpenOptions& options)
    : file_(prepareLocation(file, options)), lock_(file_) {
  std::error_code ec;
  const bool present = fs::exists(file_, ec);
  const bool existed = present && fs::file_size(file_, ec) > 0;
  try {
    db_ = std::make_unique<sql::Database>(file_, /*create=*/true);
    openOrCreate(options, existed);
  } catch (...) {
    // Nothing half-made: a project this call created but could not write (a full disk, a
    // read-only folder) is removed with its journal and lock, so no 0-byte project stays.
    if (!present) {
      db_.reset();
      for (const char* suffix : {"", "-wal", "-shm", "-journal"})
        fs::remove(fs::path(file_.string() + suffix), ec);
      fs::remove(ProjectLock::lockFileFor(file_), ec);
    }
    throw;
  }
}

ProjectStore::~ProjectStore() = default;

void ProjectStore::openOrCreate(const ProjectOpenOptions& options, bool existed) {
  // Read-only checks first: a file we refuse must stay byte-identical.
  const auto appId = db_->queryInteger("PRAGMA application_id");
  const int version = static_cast<int>(db_->queryInteger("PRAGMA user_version"));
  const int latest = project_schema::latestVersion();
  if (existed) {
    const auto tables = db_->queryInteger("SELECT count(*) FROM sqlite_master");
    if (appId != project_schema::kApplicationId && (appId != 0 || tables > 0 || version != 0))
      throw FormatError(file_.string(), "is an SQLite database but not a SLOPER4D project");
    if (version > latest)
      throw FormatError(file_.string(),
                        "was written by a newer SLOPER4D Studio (project schema version " +
                            std::to_string(version) + "; this build knows up to " +
                            std::to_string(latest) + "); it was left unchanged");
    if (options.verifyOnOpen) {
      const std::string check = db_->queryText("PRAGMA quick_check");
      if (check != "ok") throw FormatError(file_.string(), "the project file is damaged: " + check);
    }
  }
  const std::string mode = db_->queryText("PRAGMA journal_mode=WAL");
  if (mode != "wal")
    throw FormatError(file_.string(), "cannot switch to WAL journaling (got '" + mode + "')");
  db_->exec("PRAGMA synchronous=FULL; PRAGMA foreign_keys=ON; PRAGMA busy_timeout=5000;");

  if (version < latest) migrateFrom(version);

  Transaction tx(*this);
  if (version == 0) {
    setMeta("created_at", db_->queryText(std::string("SELECT ") + kNow));
    setMeta("created_by_version", S4D_VERSION_STRING);
  }
  setMeta("opened_at", db_->queryText(std::string("SELECT ") + kNow));
  setMeta("app_version", S4D_VERSION_STRING);
  if (!options.sequencePath.empty()) setMeta("sequence_path", options.sequencePath);
  tx.commit();
  pendingChanges_.clear();  // opening is not an edit anyone listens to
}

void ProjectStore::migrateFrom(int version) {
  if (version > 0) {
    // A consistent copy (WAL content included) before anything changes.
    const fs::path backup = uniqueBackupPath(file_, version);
    db_->exec("VACUUM INTO " + quoted(backup));
    backup_ = backup;
    log::info(file_.string(), ": backed up schema v", version, " to ", backup.string());
  }
  Transaction tx(*this);
  if (version == 0)
    db_->exec("PRAGMA application_id=" + std::to_string(project_schema::kApplicationId));
  for (const auto& m : project_schema::migrations()) {
    if (m.toVersion <= version) continue;
    if (version > 0)
      log::info(file_.string(), ": migrating to schema v", m.toVersion, " (", m.description, ")");
    db_->exec(m.sql);
    db_->exec("PRAGMA user_version=" + std::to_string(m.toVersion));
  }
  tx.commit();
}

int ProjectStore::schemaVersion() const {
  return static_cast<int>(db_->queryInteger("PRAGMA user_version"));
}

// ---------------------------------------------------------------- annotations

std::optional<std::string> ProjectStore::get(std::string_view kind, std::string_view key) {
  auto& s = db_->cached("SELECT value FROM annotations WHERE kind=?1 AND key=?2");
  sql::ResetOnExit reset(s);
  s.bind(1, kind).bind(2, key);
  if (!s.step()) return std::nullopt;
  return s.text(0);
}

namespace {
std::string normalisedJson(std::string_view text, std::string_view what) {
  try {
    return nlohmann::json::parse(text).dump();
  } catch (const nlohmann::json::exception& e) {
    throw InvalidArgument("value of " + std::string(what) + " is not valid JSON: " + e.what());
  }
}
}  // namespace

void ProjectStore::put(std::string_view kind, std::string_view key, std::string_view jsonValue) {
  const std::string value =
      normalisedJson(jsonValue, "annotation " + std::string(kind) + "/" + std::string(key));
  auto& s = db_->cached(
      "INSERT INTO annotations(kind, key, value, updated_at) VALUES(?1, ?2, ?3, "
      "strftime('%Y-%m-%dT%H:%M:%fZ','now')) ON CONFLICT(kind, key) DO UPDATE SET "
      "value=excluded.value, updated_at=excluded.updated_at");
  s.bind(1, kind).bind(2, key).bind(3, value).run();
  noteChange({StoreChange::Table::Annotation, std::string(kind), std::string(key), 0, 0});
}

bool ProjectStore::erase(std::string_view kind, std::string_view key) {
  auto& s = db_->cached("DELETE FROM annotations WHERE kind=?1 AND key=?2");
  s.bind(1, kind).bind(2, key).run();
  const bool existed = db_->changes() > 0;
  if (existed)
    noteChange({StoreChange::Table::Annotation, std::string(kind), std::string(key), 0, 0});
  return existed;
}

std::vector<AnnotationEntry> ProjectStore::list(std::string_view kind, std::string_view keyPrefix) {
  auto& s = db_->cached(
      "SELECT key, value, updated_at FROM annotations WHERE kind=?1 AND "
      "substr(key, 1, length(?2)) = ?2 ORDER BY key");
  sql::ResetOnExit reset(s);
  s.bind(1, kind).bind(2, keyPrefix);
  std::vector<AnnotationEntry> out;
  while (s.step()) out.push_back({s.text(0), s.text(1), s.text(2)});
  return out;
}

std::vector<std::string> ProjectStore::kinds() {
  auto& s = db_->cached("SELECT DISTINCT kind FROM annotations ORDER BY kind");
  sql::ResetOnExit reset(s);
  std::vector<std::string> out;
  while (s.step()) out.push_back(s.text(0));
  return out;
}

std::int64_t ProjectStore::count(std::string_view kind) {
  auto& s = db_->cached("SELECT count(*) FROM annotations WHERE kind=?1");
  sql::ResetOnExit reset(s);
  s.bind(1, kind);
  s.step();
  return s.integer(0);
}

// ---------------------------------------------------------------- meta

std::optional<std::string> ProjectStore::meta(std::string_view key) {
  auto& s = db_->cached("SELECT value FROM meta WHERE key=?1");
  sql::ResetOnExit reset(s);
  s.bind(1, key);
  if (!s.step()) return std::nullopt;
  return s.text(0);
}

void ProjectStore::setMeta(std::string_view key, std::string_view value) {
  auto& s = db_->cached(
      "INSERT INTO meta(key, value) VALUES(?1, ?2) ON CONFLICT(key) DO UPDATE SET "
      "value=excluded.value");
  s.bind(1, key).bind(2, value).run();
  noteChange({StoreChange::Table::Meta, std::string(key), {}, 0, 0});
}

// ---------------------------------------------------------------- transactions

ProjectStore::Transaction::Transaction(ProjectStore& store)
    : store_(store), depth_(store.txDepth_), changesMark_(store.pendingChanges_.size()) {
  if (depth_ == 0)
    store_.db_->exec("BEGIN IMMEDIATE");
  else
    store_.db_->exec("SAVEPOINT s4d_sp" + std::to_string(depth_));
  ++store_.txDepth_;
}

void ProjectStore::Transaction::commit() {
  if (done_) throw InvalidArgument("transaction committed twice");
  if (depth_ == 0)
    store_.db_->exec("COMMIT");
  else
    store_.db_->exec("RELEASE s4d_sp" + std::to_string(depth_));
  done_ = true;
  --store_.txDepth_;
  if (depth_ == 0) store_.flushChanges();
}

ProjectStore::Transaction::~Transaction() {
  if (done_) return;
  --store_.txDepth_;
  if (store_.pendingChanges_.size() > changesMark_) store_.pendingChanges_.resize(changesMark_);
  try {
    if (depth_ == 0) {
      // SQLite may already have rolled back by itself (disk full, I/O error).
      if (store_.db_->inTransaction()) store_.db_->exec("ROLLBACK");
    } else {
      const std::string name = "s4d_sp" + std::to_string(depth_);
      store_.db_->exec("ROLLBACK TO " + name + "; RELEASE " + name);
    }
  } catch (const std::exception& e) {
    log::error(store_.file_.string(), ": rollback failed: ", e.what());
  }
}

void ProjectStore::setChangeListener(std::function<void(const StoreChange&)> listener) {
  listener_ = std::move(listener);
}

void ProjectStore::noteChange(StoreChange change) {
  if (!listener_) return;
  pendingChanges_.push_back(std::move(change));
  if (txDepth_ == 0) flushChanges();
}

void ProjectStore::flushChanges() {
  auto changes = std::move(pendingChanges_);
  pendingChanges_.clear();
  if (!listener_) return;
  for (const auto& c : changes) listener_(c);
}

std::string ProjectStore::integrityCheck() {
  auto s = db_->prepare("PRAGMA integrity_check");
  std::string out;
  while (s.step()) {
    if (!out.empty()) out += '\n';
    out += s.text(0);
  }
  return out;
}

std::string ProjectStore::pragma(std::string_view name) {
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
      throw InvalidArgument("not a pragma name: " + std::string(name));
  return db_->queryText("PRAGMA " + std::string(name));
}

}  // namespace s4d
