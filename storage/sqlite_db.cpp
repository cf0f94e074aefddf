#include "storage/sqlite_db.h"

#include <chrono>
#include <filesystem>
#include <thread>

#include <sqlite3.h>

#include "core/error.h"

namespace zsm {

void SqliteDb::Closer::operator()(sqlite3* db) const { sqlite3_close_v2(db); }
void SqliteStatement::Finalizer::operator()(sqlite3_stmt* stmt) const { sqlite3_finalize(stmt); }

namespace {

constexpr int kBusyTimeoutMs = 10000;  // how long a statement waits for another connection's lock

// `path` as an SQLite URI file name with `query` ("immutable=1"): '%', '?' and '#' escaped.
std::string file_uri(const std::string& path, const std::string& query) {
  std::string uri = "file:";
  for (const char ch : path) {
    if (ch == '%') uri += "%25";
    else if (ch == '?') uri += "%3f";
    else if (ch == '#') uri += "%23";
    else uri += ch;
  }
  return uri + "?" + query;
}

}  // namespace

SqliteDb::SqliteDb(const std::string& path, Mode mode, const std::string& example_name) : path_(path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))  // SQLite would say only "unable to open database file"
    throw InputError(path, "is a folder, not an SQLite database: give a file name in it (e.g. " +
                               (std::filesystem::path(path) / example_name).string() + ")");
  sqlite3* raw = nullptr;
  const int flags = mode == Mode::kReadOnly ? SQLITE_OPEN_READONLY
                                            : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  int rc = sqlite3_open_v2(path.c_str(), &raw, flags | SQLITE_OPEN_NOMUTEX, nullptr);
  db_.reset(raw);
  if (rc == SQLITE_OK && mode == Mode::kReadOnly) {
    // A WAL database (the catalog's and the bank's mode) in a folder this process cannot write:
    // reading needs its -shm index, which SQLite cannot create there ("attempt to write a readonly
    // database", on a shared corpus or a read-only mount). No writer holds it then (a writer's
    // index would exist), so the file is read as immutable: no locks, no index.
    const int probe = sqlite3_exec(raw, "SELECT count(*) FROM sqlite_master", nullptr, nullptr, nullptr) & 0xff;
    if (probe == SQLITE_READONLY || probe == SQLITE_CANTOPEN) {
      db_.reset();
      raw = nullptr;
      rc = sqlite3_open_v2(file_uri(path, "immutable=1").c_str(), &raw, flags | SQLITE_OPEN_NOMUTEX | SQLITE_OPEN_URI, nullptr);
      db_.reset(raw);
    }
  }
  if (rc != SQLITE_OK) {
    const std::string message = raw ? sqlite3_errmsg(raw) : sqlite3_errstr(rc);
    throw InputError(path, "cannot open the SQLite database (" + message + ")");
  }
  sqlite3_busy_timeout(raw, kBusyTimeoutMs);
  sqlite3_extended_result_codes(raw, 1);
}

void SqliteDb::use_wal() {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(kBusyTimeoutMs);
  for (;;) {
    char* message = nullptr;
    const int rc = sqlite3_exec(db_.get(), "PRAGMA journal_mode = WAL", nullptr, nullptr, &message);
    const std::string text = message ? message : "unknown error";
    sqlite3_free(message);
    if (rc == SQLITE_OK) return;
    if (((rc & 0xff) != SQLITE_BUSY && (rc & 0xff) != SQLITE_LOCKED) || std::chrono::steady_clock::now() > deadline)
      throw Error(path_ + ": SQLite error in 'PRAGMA journal_mode = WAL': " + text);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

void SqliteDb::fail(const std::string& what) const {
  throw Error(path_ + ": SQLite error in " + what + ": " + sqlite3_errmsg(db_.get()));
}

void SqliteDb::exec(const std::string& sql) {
  char* message = nullptr;
  if (sqlite3_exec(db_.get(), sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string text = message ? message : "unknown error";
    sqlite3_free(message);
    throw Error(path_ + ": SQLite error in '" + sql.substr(0, 60) + "': " + text);
  }
}

SqliteStatement SqliteDb::prepare(const std::string& sql) const { return SqliteStatement(*this, sql); }

std::string SqliteDb::query_text(const std::string& sql) const {
  SqliteStatement s(*this, sql);
  return s.step() ? s.column_text(0) : std::string();
}

std::int64_t SqliteDb::query_int(const std::string& sql) const {
  SqliteStatement s(*this, sql);
  return s.step() ? s.column_int(0) : 0;
}

SqliteStatement::SqliteStatement(const SqliteDb& db, const std::string& sql) : db_(&db) {
  sqlite3_stmt* raw = nullptr;
  if (sqlite3_prepare_v2(db.get(), sql.c_str(), -1, &raw, nullptr) != SQLITE_OK)
    db.fail("prepare '" + sql.substr(0, 60) + "'");
  stmt_.reset(raw);
}

SqliteStatement& SqliteStatement::bind(int index, const std::string& value) {
  if (sqlite3_bind_text(stmt_.get(), index, value.data(), static_cast<int>(value.size()), SQLITE_TRANSIENT) != SQLITE_OK)
    db_->fail("bind");
  return *this;
}
SqliteStatement& SqliteStatement::bind(int index, std::int64_t value) {
  if (sqlite3_bind_int64(stmt_.get(), index, value) != SQLITE_OK) db_->fail("bind");
  return *this;
}
SqliteStatement& SqliteStatement::bind(int index, double value) {
  if (sqlite3_bind_double(stmt_.get(), index, value) != SQLITE_OK) db_->fail("bind");
  return *this;
}
SqliteStatement& SqliteStatement::bind_null(int index) {
  if (sqlite3_bind_null(stmt_.get(), index) != SQLITE_OK) db_->fail("bind");
  return *this;
}

SqliteStatement& SqliteStatement::bind_blob(int index, const void* data, std::size_t bytes) {
  if (sqlite3_bind_blob64(stmt_.get(), index, data, static_cast<sqlite3_uint64>(bytes), SQLITE_TRANSIENT) != SQLITE_OK)
    db_->fail("bind");
  return *this;
}

bool SqliteStatement::step() {
  const int rc = sqlite3_step(stmt_.get());
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  db_->fail(std::string("step '") + sqlite3_sql(stmt_.get()) + "'");
}

void SqliteStatement::run() {
  while (step()) {
  }
  reset();
}

void SqliteStatement::reset() {
  sqlite3_reset(stmt_.get());
  sqlite3_clear_bindings(stmt_.get());
}

std::string SqliteStatement::column_text(int column) const {
  const auto* text = sqlite3_column_text(stmt_.get(), column);
  if (text == nullptr) return {};
  return std::string(reinterpret_cast<const char*>(text), static_cast<std::size_t>(sqlite3_column_bytes(stmt_.get(), column)));
}
std::string_view SqliteStatement::column_text_view(int column) const {
  const auto* text = sqlite3_column_text(stmt_.get(), column);
  if (text == nullptr) return {};
  return {reinterpret_cast<const char*>(text), static_cast<std::size_t>(sqlite3_column_bytes(stmt_.get(), column))};
}
std::int64_t SqliteStatement::column_int(int column) const { return sqlite3_column_int64(stmt_.get(), column); }
double SqliteStatement::column_double(int column) const { return sqlite3_column_double(stmt_.get(), column); }
bool SqliteStatement::column_is_null(int column) const { return sqlite3_column_type(stmt_.get(), column) == SQLITE_NULL; }
const void* SqliteStatement::column_blob(int column) const { return sqlite3_column_blob(stmt_.get(), column); }
std::size_t SqliteStatement::column_bytes(int column) const {
  return static_cast<std::size_t>(sqlite3_column_bytes(stmt_.get(), column));
}

SqliteTransaction::SqliteTransaction(SqliteDb& db) : db_(db) { db_.exec("BEGIN IMMEDIATE"); }
SqliteTransaction::~SqliteTransaction() {
  if (!done_) {
    try {
      db_.exec("ROLLBACK");
    } catch (...) {
    }
  }
}
void SqliteTransaction::commit() {
  db_.exec("COMMIT");
  done_ = true;
}

}  // namespace zsm
