#pragma once
// A thin RAII layer over the SQLite C API for the project module's own .cpp files.
// sqlite3.h stays out of headers: only opaque handles are declared here. Every failure
// throws FormatError naming the database file and SQLite's own message.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>

struct sqlite3;
struct sqlite3_stmt;

namespace s4d::sql {

class Statement {
 public:
  Statement(sqlite3* db, std::string_view sql, const std::string& file);
  ~Statement();
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&&) = delete;
  Statement(const Statement&) = delete;

  // Parameters are 1-based, as in SQLite.
  Statement& bind(int index, std::string_view text);
  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, const std::optional<std::int64_t>& value);
  Statement& bindNull(int index);

  // True when a row is available; false when the statement is done.
  bool step();
  // Steps once and expects no row (INSERT, UPDATE, DELETE).
  void run();
  // Back to the start with bindings cleared; releases any read snapshot.
  void reset() noexcept;

  bool isNull(int column) const;
  std::int64_t integer(int column) const;
  std::string text(int column) const;
  std::optional<std::int64_t> optionalInteger(int column) const;

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
  const std::string& file_;
};

// Resets a (cached) statement when the scope ends, also on exceptions.
class ResetOnExit {
 public:
  explicit ResetOnExit(Statement& s) : s_(s) {}
  ~ResetOnExit() { s_.reset(); }
  ResetOnExit(const ResetOnExit&) = delete;
  ResetOnExit& operator=(const ResetOnExit&) = delete;

 private:
  Statement& s_;
};

class Database {
 public:
  // Opens read-write; creates the file only when `create` is true.
  Database(const std::filesystem::path& file, bool create);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  const std::string& file() const { return file_; }
  // Runs one or more statements that return nothing of interest.
  void exec(std::string_view sql);
  std::int64_t queryInteger(std::string_view sql);
  std::string queryText(std::string_view sql);
  Statement prepare(std::string_view sql);
  // A statement prepared once per connection and reused (fast path for hot queries).
  Statement& cached(const char* sql);
  // Rows changed by the last INSERT/UPDATE/DELETE.
  int changes() const;
  bool inTransaction() const;
  [[noreturn]] void fail(int rc, std::string_view context) const;

 private:
  std::string file_;
  sqlite3* db_ = nullptr;
  std::unordered_map<const char*, std::unique_ptr<Statement>> cache_;
};

}  // namespace s4d::sql
