#pragma once
// Minimal RAII over the SQLite C API: a connection and prepared statements. Errors throw
// std::runtime_error with the database path and SQLite's message.

#include <sqlite3.h>

#include <optional>
#include <string>

namespace canyon::store::sql {

class Db {
 public:
  Db() = default;
  explicit Db(const std::string& path, bool read_only = false);
  // Read-only and `immutable=1`: no locks, no -wal/-shm files (for a file nobody writes
  // meanwhile, possibly on a network filesystem where SQLite's locking does not work).
  static Db immutable(const std::string& path);
  ~Db();
  Db(Db&& o) noexcept : db_(o.db_), path_(std::move(o.path_)) { o.db_ = nullptr; }
  Db& operator=(Db&& o) noexcept;

  void exec(const std::string& sql);
  sqlite3* raw() const { return db_; }
  const std::string& path() const { return path_; }
  [[noreturn]] void fail(const std::string& what) const;

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
};

class Stmt {
 public:
  Stmt(const Db& db, const char* sql);
  ~Stmt();
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;

  Stmt& bind(int i, const std::string& v);
  Stmt& bind(int i, const char* v) { return bind(i, std::string(v)); }
  Stmt& bind(int i, double v);
  Stmt& bind(int i, long long v);
  Stmt& bind(int i, int v) { return bind(i, static_cast<long long>(v)); }
  Stmt& bind(int i, long v) { return bind(i, static_cast<long long>(v)); }
  Stmt& bind_null(int i);
  Stmt& bind_blob(int i, const std::string& bytes);
  Stmt& bind_opt(int i, std::optional<double> v) { return v ? bind(i, *v) : bind_null(i); }

  bool step();  // true while a row is available
  void run() {  // step a statement that returns no row, then reset it for reuse
    step();
    reset();
  }
  void reset();

  std::string text(int col) const;
  double real(int col) const;
  long long integer(int col) const;
  bool is_null(int col) const;
  int type(int col) const;  // SQLITE_INTEGER, SQLITE_FLOAT, SQLITE_TEXT, SQLITE_BLOB, SQLITE_NULL
  std::string blob(int col) const;

 private:
  const Db& db_;
  sqlite3_stmt* stmt_ = nullptr;
};

// BEGIN IMMEDIATE ... COMMIT, rolled back if not committed.
class Transaction {
 public:
  explicit Transaction(Db& db);
  ~Transaction();
  void commit();

 private:
  Db& db_;
  bool done_ = false;
};

}  // namespace canyon::store::sql
