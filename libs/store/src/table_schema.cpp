#include "table_schema.hpp"

namespace canyon::store::sql {

Value column_value(const Stmt& s, int col) {
  switch (s.type(col)) {
    case SQLITE_INTEGER:
      return s.integer(col);
    case SQLITE_FLOAT:
      return s.real(col);
    case SQLITE_TEXT:
      return s.text(col);
    case SQLITE_BLOB:
      return Blob{s.blob(col)};
    default:
      return std::monostate{};
  }
}

void bind_value(Stmt& s, int index, const Value& v) {
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, std::monostate>) {
          s.bind_null(index);
        } else if constexpr (std::is_same_v<T, Blob>) {
          s.bind_blob(index, x.bytes);
        } else {
          s.bind(index, x);
        }
      },
      v);
}

std::vector<std::string> table_columns(const Db& db, const std::string& table,
                                       const std::string& schema) {
  Stmt s(db, ("PRAGMA " + schema + ".table_info(" + table + ")").c_str());
  std::vector<std::string> out;
  while (s.step()) out.push_back(s.text(1));
  return out;
}

}  // namespace canyon::store::sql
