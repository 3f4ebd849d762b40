#pragma once
// Tables declared once: each table of the index is a list of columns (name, SQL type and
// constraints, how the column reads and writes a row struct), and every statement that names
// columns is generated from it: CREATE (for tables and columns added since the v1 migration),
// INSERT, SELECT, and the copy of a shard fragment's rows. Adding a column is one edit here: an
// index made before it gains the column (ALTER TABLE ... ADD COLUMN with its default) the next
// time a writer opens it, and older canyons keep reading the columns they know.

#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "sqlite_db.hpp"

namespace canyon::store::sql {

struct Blob {
  std::string bytes;
};
using Value = std::variant<std::monostate, long long, double, std::string, Blob>;

// Reads column `col` of the current row as what SQLite holds there.
Value column_value(const Stmt& s, int col);
void bind_value(Stmt& s, int index, const Value& v);

inline long long as_int(const Value& v) {
  if (const long long* i = std::get_if<long long>(&v)) return *i;
  if (const double* d = std::get_if<double>(&v)) return static_cast<long long>(*d);
  return 0;
}
inline double as_real(const Value& v) {
  if (const double* d = std::get_if<double>(&v)) return *d;
  if (const long long* i = std::get_if<long long>(&v)) return static_cast<double>(*i);
  return 0;
}
inline std::string as_text(const Value& v) {
  if (const std::string* s = std::get_if<std::string>(&v)) return *s;
  if (const Blob* b = std::get_if<Blob>(&v)) return b->bytes;
  return "";
}
inline std::optional<double> as_opt_real(const Value& v) {
  if (std::holds_alternative<std::monostate>(v)) return std::nullopt;
  return as_real(v);
}
inline std::optional<std::string> as_opt_text(const Value& v) {
  if (std::holds_alternative<std::monostate>(v)) return std::nullopt;
  return as_text(v);
}

template <class Row>
struct Column {
  std::string name;
  std::string type;  // e.g. "TEXT NOT NULL", "INTEGER NOT NULL DEFAULT 0"
  std::function<Value(const Row&)> get;
  std::function<void(Row&, const Value&)> set;
};

// Columns of common shapes for a direct member.
template <class Row>
Column<Row> text_column(const char* name, const char* type, std::string Row::*m) {
  return {name, type, [m](const Row& r) { return Value(r.*m); },
          [m](Row& r, const Value& v) { r.*m = as_text(v); }};
}
template <class Row, class Int>
Column<Row> int_column(const char* name, const char* type, Int Row::*m) {
  return {name, type, [m](const Row& r) { return Value(static_cast<long long>(r.*m)); },
          [m](Row& r, const Value& v) { r.*m = static_cast<Int>(as_int(v)); }};
}
template <class Row>
Column<Row> real_column(const char* name, const char* type, double Row::*m) {
  return {name, type, [m](const Row& r) { return Value(r.*m); },
          [m](Row& r, const Value& v) { r.*m = as_real(v); }};
}
template <class Row>
Column<Row> opt_real_column(const char* name, const char* type, std::optional<double> Row::*m) {
  return {name, type, [m](const Row& r) { return r.*m ? Value(*(r.*m)) : Value(std::monostate{}); },
          [m](Row& r, const Value& v) { r.*m = as_opt_real(v); }};
}
template <class Row>
Column<Row> opt_text_column(const char* name, const char* type,
                            std::optional<std::string> Row::*m) {
  return {name, type, [m](const Row& r) { return r.*m ? Value(*(r.*m)) : Value(std::monostate{}); },
          [m](Row& r, const Value& v) { r.*m = as_opt_text(v); }};
}

template <class Row>
struct Table {
  std::string name;
  std::vector<Column<Row>> columns;
  std::string constraints;  // table constraints, e.g. "PRIMARY KEY (slot_id, height_idx)"

  // "a, b, c" (with `prefix` before each name, e.g. "u."), leaving out `skip`.
  std::string names(const std::string& prefix = "", const std::string& skip = "") const {
    std::string out;
    for (const auto& c : columns) {
      if (c.name == skip) continue;
      out += (out.empty() ? "" : ", ") + prefix + c.name;
    }
    return out;
  }
  std::string create_sql() const {
    std::string out = "CREATE TABLE IF NOT EXISTS " + name + " (";
    for (std::size_t i = 0; i < columns.size(); ++i)
      out += (i ? ", " : "") + columns[i].name + " " + columns[i].type;
    if (!constraints.empty()) out += ", " + constraints;
    return out + ")";
  }
  // `verb` INTO name (columns but `skip`) VALUES (?, ...): bind with bind_row(s, row, skip).
  std::string insert_sql(const std::string& verb = "INSERT OR REPLACE",
                         const std::string& skip = "") const {
    std::string q;
    for (const auto& c : columns)
      if (c.name != skip) q += q.empty() ? "?" : ", ?";
    return verb + " INTO " + name + " (" + names("", skip) + ") VALUES (" + q + ")";
  }
  // SELECT every column FROM `from` (default this table) `tail` (WHERE/ORDER BY ...).
  std::string select_sql(const std::string& tail = "", const std::string& from = "",
                         const std::string& prefix = "") const {
    return "SELECT " + names(prefix) + " FROM " + (from.empty() ? name : from) + " " + tail;
  }
  void bind_row(Stmt& s, const Row& r, const std::string& skip = "", int first = 1) const {
    int i = first;
    for (const auto& c : columns)
      if (c.name != skip) bind_value(s, i++, c.get(r));
  }
  Row read_row(const Stmt& s, int first = 0) const {
    Row r{};
    for (std::size_t i = 0; i < columns.size(); ++i)
      columns[i].set(r, column_value(s, first + static_cast<int>(i)));
    return r;
  }

  // Creates the table if it is missing, and adds declared columns an older index lacks.
  void ensure(Db& db) const;
};

// Every row `tail` (WHERE ... ORDER BY ...) selects; `bind` binds its parameters.
template <class Row>
std::vector<Row> select_rows(const Db& db, const Table<Row>& t, const std::string& tail = "",
                             const std::function<void(Stmt&)>& bind = {}) {
  Stmt s(db, t.select_sql(tail).c_str());
  if (bind) bind(s);
  std::vector<Row> out;
  while (s.step()) out.push_back(t.read_row(s));
  return out;
}

// Inserts `rows` with `verb`.
template <class Row>
void insert_rows(Db& db, const Table<Row>& t, const std::vector<Row>& rows,
                 const std::string& verb = "INSERT OR REPLACE") {
  Stmt s(db, t.insert_sql(verb).c_str());
  for (const Row& r : rows) {
    t.bind_row(s, r);
    s.run();
  }
}

// Copies every row of `from_schema`.table (an attached database) into the main one with
// `verb` ("INSERT OR REPLACE", ...), through the table's declared columns, so a column added to
// the declaration is merged too; `edit` may change each row on the way (e.g. remap ids).
template <class Row>
void copy_rows(Db& db, const Table<Row>& t, const std::string& from_schema, const std::string& verb,
               const std::string& skip = "", const std::function<void(Row&)>& edit = {}) {
  Stmt read(db, t.select_sql("", from_schema + "." + t.name).c_str());
  Stmt write(db, t.insert_sql(verb, skip).c_str());
  while (read.step()) {
    Row r = t.read_row(read);
    if (edit) edit(r);
    t.bind_row(write, r, skip);
    write.run();
  }
}

// Column names of an existing table, in order (PRAGMA table_info); empty if there is none.
std::vector<std::string> table_columns(const Db& db, const std::string& table,
                                       const std::string& schema = "main");

template <class Row>
void Table<Row>::ensure(Db& db) const {
  const std::vector<std::string> have = table_columns(db, name);
  if (have.empty()) {
    db.exec(create_sql());
    return;
  }
  for (const auto& c : columns) {
    bool present = false;
    for (const auto& h : have) present = present || h == c.name;
    if (!present) db.exec("ALTER TABLE " + name + " ADD COLUMN " + c.name + " " + c.type);
  }
}

}  // namespace canyon::store::sql
