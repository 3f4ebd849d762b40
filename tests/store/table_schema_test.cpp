// Tables declared once (libs/store/src/table_schema.hpp): a fresh index has exactly the
// declared columns of every table (the v1 migration and the declarations agree); a column added
// to a declaration reaches an older index when a writer opens it, and a merge carries it.
#include "table_schema.hpp"

#include <gtest/gtest.h>

#include <optional>

#include "index_tables.hpp"
#include "sqlite_db.hpp"
#include "store_index.hpp"
#include "test_data.hpp"

using namespace canyon;
using namespace canyon::store;

namespace {

struct Sample {
  std::string name;
  long count = 0;
  std::optional<double> weight;  // the column added in "version 2"
};

sql::Table<Sample> version1() {
  return {"samples",
          {sql::text_column("name", "TEXT PRIMARY KEY", &Sample::name),
           sql::int_column("count", "INTEGER NOT NULL DEFAULT 0", &Sample::count)},
          ""};
}

sql::Table<Sample> version2() {
  sql::Table<Sample> t = version1();
  t.columns.push_back(sql::opt_real_column("weight", "REAL", &Sample::weight));  // one edit
  return t;
}

void insert(sql::Db& db, const sql::Table<Sample>& t, const Sample& s) {
  sql::Stmt st(db, t.insert_sql().c_str());
  t.bind_row(st, s);
  st.run();
}

std::vector<Sample> rows(const sql::Db& db, const sql::Table<Sample>& t) {
  sql::Stmt st(db, t.select_sql("ORDER BY name").c_str());
  std::vector<Sample> out;
  while (st.step()) out.push_back(t.read_row(st));
  return out;
}

template <class Row>
void expect_declared(const sql::Db& db, const sql::Table<Row>& t) {
  std::vector<std::string> declared;
  for (const auto& c : t.columns) declared.push_back(c.name);
  EXPECT_EQ(sql::table_columns(db, t.name), declared) << t.name;
}

}  // namespace

TEST(TableSchema, FreshIndexHasExactlyTheDeclaredColumns) {
  test::ScratchDir dir;
  const std::string path = dir.file("index.gpkg");
  { StoreIndex idx(path); }
  const sql::Db db(path, true);
  EXPECT_TRUE(missing_columns(db).empty());
  expect_declared(db, meta_table());
  expect_declared(db, runs_table());
  expect_declared(db, slots_table());
  expect_declared(db, heights_table());
  expect_declared(db, tiles_table());
  expect_declared(db, expected_table());
  expect_declared(db, units_table());
  expect_declared(db, rasters_table());
  expect_declared(db, mosaics_table());
  expect_declared(db, variables_table());
}

TEST(TableSchema, AnAddedColumnReachesOldIndexesAndRoundTripsAMerge) {
  test::ScratchDir dir;
  // An "old" database made with version 1 of the table.
  sql::Db old_db(dir.file("old.sqlite"));
  version1().ensure(old_db);
  insert(old_db, version1(), {"a", 1, std::nullopt});
  // Opened by a "newer" writer: the column is added, old rows read it as NULL.
  version2().ensure(old_db);
  EXPECT_EQ(sql::table_columns(old_db, "samples"),
            (std::vector<std::string>{"name", "count", "weight"}));
  insert(old_db, version2(), {"b", 2, 0.5});
  // A fragment made with version 2 only, merged in through the declaration.
  {
    sql::Db frag(dir.file("frag.sqlite"));
    version2().ensure(frag);
    insert(frag, version2(), {"c", 3, 7.25});
    insert(frag, version2(), {"b", 20, 1.5});  // replaces b
  }
  sql::Stmt attach(old_db, "ATTACH DATABASE ? AS frag");
  attach.bind(1, dir.file("frag.sqlite")).run();
  sql::copy_rows(old_db, version2(), "frag", "INSERT OR REPLACE");
  old_db.exec("DETACH DATABASE frag");
  const auto got = rows(old_db, version2());
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0].name, "a");
  EXPECT_FALSE(got[0].weight.has_value());
  EXPECT_EQ(got[1].name, "b");
  EXPECT_EQ(got[1].count, 20);
  EXPECT_EQ(got[1].weight, 1.5);
  EXPECT_EQ(got[2].name, "c");
  EXPECT_EQ(got[2].count, 3);
  EXPECT_EQ(got[2].weight, 7.25);
  // An older reader (version 1) still reads the columns it knows.
  EXPECT_EQ(rows(old_db, version1()).size(), 3u);
}
