#include "core/project/sqlite_db.h"

#include <sqlite3.h>

#include "core/base/error.h"

namespace s4d::sql {

namespace {
[[noreturn]] void throwSqlite(sqlite3* db, int rc, const std::string& file,
                              std::string_view context) {
  std::string message = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
  if (rc == SQLITE_NOTADB) message = "not an SQLite project file (" + message + ")";
  if (rc == SQLITE_CORRUPT) message = "the project file is damaged (" + message + ")";
  throw FormatError(file, message + " [while " + std::string(context) + "]");
}
}  // namespace

Statement::Statement(sqlite3* db, std::string_view sql, const std::string& file)
    : db_(db), file_(file) {
  const int rc = sqlite3_prepare_v3(db, sql.data(), static_cast<int>(sql.size()),
                                    SQLITE_PREPARE_PERSISTENT, &stmt_, nullptr);
  if (rc != SQLITE_OK) throwSqlite(db, rc, file_, sql);
}

Statement::~Statement() {
  sqlite3_finalize(stmt_);
}

Statement::Statement(Statement&& other) noexcept
    : db_(other.db_), stmt_(other.stmt_), file_(other.file_) {
  other.stmt_ = nullptr;
}

Statement& Statement::bind(int index, std::string_view text) {
  // A default string_view has no data pointer, which SQLite would bind as NULL.
  const char* data = text.data() ? text.data() : "";
  const int rc =
      sqlite3_bind_text(stmt_, index, data, static_cast<int>(text.size()), SQLITE_TRANSIENT);
  if (rc != SQLITE_OK) throwSqlite(db_, rc, file_, "binding a parameter");
  return *this;
}

Statement& Statement::bind(int index, std::int64_t value) {
  const int rc = sqlite3_bind_int64(stmt_, index, value);
  if (rc != SQLITE_OK) throwSqlite(db_, rc, file_, "binding a parameter");
  return *this;
}

Statement& Statement::bind(int index, const std::optional<std::int64_t>& value) {
  return value ? bind(index, *value) : bindNull(index);
}

Statement& Statement::bindNull(int index) {
  const int rc = sqlite3_bind_null(stmt_, index);
  if (rc != SQLITE_OK) throwSqlite(db_, rc, file_, "binding a parameter");
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  const std::string sqlText = sqlite3_sql(stmt_) ? sqlite3_sql(stmt_) : "a statement";
  reset();
  throwSqlite(db_, rc, file_, sqlText);
}

void Statement::run() {
  step();
  reset();
}

void Statement::reset() noexcept {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

bool Statement::isNull(int column) const {
  return sqlite3_column_type(stmt_, column) == SQLITE_NULL;
}

std::int64_t Statement::integer(int column) const {
  return sqlite3_column_int64(stmt_, column);
}

std::string Statement::text(int column) const {
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, column));
  return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column)))
           : std::string();
}

std::optional<std::int64_t> Statement::optionalInteger(int column) const {
  if (isNull(column)) return std::nullopt;
  return integer(column);
}

Database::Database(const std::filesystem::path& file, bool create) : file_(file.string()) {
  const int flags =
      SQLITE_OPEN_READWRITE | SQLITE_OPEN_FULLMUTEX | (create ? SQLITE_OPEN_CREATE : 0);
  const int rc = sqlite3_open_v2(file_.c_str(), &db_, flags, nullptr);
  if (rc != SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close(db_);
    db_ = nullptr;
    throw FormatError(file_, "cannot open: " + message);
  }
  sqlite3_extended_result_codes(db_, 0);
}

Database::~Database() {
  cache_.clear();  // statements must be finalized before the connection closes
  sqlite3_close(db_);
}

void Database::exec(std::string_view sql) {
  const std::string text(sql);
  const int rc = sqlite3_exec(db_, text.c_str(), nullptr, nullptr, nullptr);
  if (rc != SQLITE_OK) fail(rc, sql);
}

std::int64_t Database::queryInteger(std::string_view sql) {
  Statement s(db_, sql, file_);
  if (!s.step()) throw FormatError(file_, "no result from " + std::string(sql));
  return s.integer(0);
}

std::string Database::queryText(std::string_view sql) {
  Statement s(db_, sql, file_);
  if (!s.step()) throw FormatError(file_, "no result from " + std::string(sql));
  return s.text(0);
}

Statement Database::prepare(std::string_view sql) {
  return Statement(db_, sql, file_);
}

Statement& Database::cached(const char* sql) {
  auto it = cache_.find(sql);
  if (it == cache_.end())
    it = cache_.emplace(sql, std::make_unique<Statement>(db_, sql, file_)).first;
  return *it->second;
}

int Database::changes() const {
  return sqlite3_changes(db_);
}

bool Database::inTransaction() const {
  return sqlite3_get_autocommit(db_) == 0;
}

void Database::fail(int rc, std::string_view context) const {
  throwSqlite(db_, rc, file_, context);
}

}  // namespace s4d::sql
