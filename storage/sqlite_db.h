#pragma once
// Thin RAII over the SQLite C API: a connection and prepared statements. Every failure throws
// zsm::Error naming the database file and SQLite's message. Shared by the catalog and, later, the
// style bank.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;

namespace zsm {

class SqliteStatement;

class SqliteDb {
 public:
  enum class Mode { kReadWriteCreate, kReadOnly };
  // Opens (and for kReadWriteCreate creates) the database; sets a busy timeout. `example_name`: the
  // file name suggested when `path` is a folder ("catalog.db", "bank.db").
  SqliteDb(const std::string& path, Mode mode, const std::string& example_name = "catalog.db");
  SqliteDb(SqliteDb&&) noexcept = default;
  SqliteDb& operator=(SqliteDb&&) noexcept = default;

  const std::string& path() const { return path_; }
  sqlite3* get() const { return db_.get(); }

  // Runs one or more statements without results (schema, pragmas, BEGIN/COMMIT).
  void exec(const std::string& sql);
  SqliteStatement prepare(const std::string& sql) const;
  // The first column of the first row of `sql`, as text; empty when no row.
  std::string query_text(const std::string& sql) const;
  std::int64_t query_int(const std::string& sql) const;
  // PRAGMA journal_mode = WAL. The switch takes an exclusive lock, and SQLite does not wait for it
  // as it waits for others (no busy handler): two processes opening one new file at once made one
  // fail with "database is locked". Retried here for up to the busy timeout.
  void use_wal();

  [[noreturn]] void fail(const std::string& what) const;

 private:
  struct Closer {
    void operator()(sqlite3* db) const;
  };
  std::string path_;
  std::unique_ptr<sqlite3, Closer> db_;
};

// A prepared statement. Bind parameters are 1-based as in SQLite; columns are 0-based.
class SqliteStatement {
 public:
  SqliteStatement(const SqliteDb& db, const std::string& sql);

  SqliteStatement& bind(int index, const std::string& value);
  SqliteStatement& bind(int index, std::int64_t value);
  SqliteStatement& bind(int index, double value);
  SqliteStatement& bind_null(int index);
  // A blob, copied by SQLite (the buffer may go away after the call).
  SqliteStatement& bind_blob(int index, const void* data, std::size_t bytes);

  // Advances to the next row: true when a row is available, false when done.
  bool step();
  // Runs a statement without results to completion and resets it for reuse.
  void run();
  void reset();

  std::string column_text(int column) const;
  // The text without a copy, valid until the next step() or reset().
  std::string_view column_text_view(int column) const;
  std::int64_t column_int(int column) const;
  double column_double(int column) const;
  bool column_is_null(int column) const;
  // A blob column: its bytes, valid until the next step(), reset() or column call on this column.
  const void* column_blob(int column) const;
  std::size_t column_bytes(int column) const;

 private:
  struct Finalizer {
    void operator()(sqlite3_stmt* stmt) const;
  };
  const SqliteDb* db_;
  std::unique_ptr<sqlite3_stmt, Finalizer> stmt_;
};

// BEGIN IMMEDIATE on construction, ROLLBACK on destruction unless commit() was called.
class SqliteTransaction {
 public:
  explicit SqliteTransaction(SqliteDb& db);
  ~SqliteTransaction();
  SqliteTransaction(const SqliteTransaction&) = delete;
  SqliteTransaction& operator=(const SqliteTransaction&) = delete;
  void commit();

 private:
  SqliteDb& db_;
  bool done_ = false;
};

}  // namespace zsm
