// The one CSV reader/writer (RFC 4180): quoted commas, quotes and line breaks; line numbers of
// records in errors; writing quotes only what needs it and guards against formula injection;
// what it writes reads back as the same fields.
#include "canyon/core/csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "canyon/core/error.hpp"

using namespace canyon;

namespace {
std::vector<csv::Record> read_all(const std::string& text) {
  std::istringstream in(text);
  csv::Reader r(in, "t.csv");
  std::vector<csv::Record> out;
  csv::Record rec;
  while (r.next(rec)) out.push_back(rec);
  return out;
}
}  // namespace

TEST(Csv, RecordsFollowRfc4180) {
  EXPECT_EQ(csv::parse_line("a,b,,c"), (std::vector<std::string>{"a", "b", "", "c"}));
  EXPECT_EQ(csv::parse_line("D1,\"x, \"\"y\"\" z\",3"),
            (std::vector<std::string>{"D1", "x, \"y\" z", "3"}));
  EXPECT_EQ(csv::parse_line("\"\""), (std::vector<std::string>{""}));
  EXPECT_EQ(csv::parse_line("a,"), (std::vector<std::string>{"a", ""}));
  EXPECT_EQ(csv::parse_line("a,b\r"), (std::vector<std::string>{"a", "b"}));
  EXPECT_THROW(csv::parse_line("a,\"open"), std::invalid_argument);
  EXPECT_THROW(csv::parse_line("a,b\"c"), std::invalid_argument);
  EXPECT_THROW(csv::parse_line("\"a\"b"), std::invalid_argument);
}

TEST(Csv, QuotedLineBreaksStayInOneRecordAndLinesAreCounted) {
  const auto recs = read_all("id,text\r\nR1,\"two\nlines, and a comma\"\n\nR2,plain\n");
  ASSERT_EQ(recs.size(), 3u);
  EXPECT_EQ(recs[1].fields, (std::vector<std::string>{"R1", "two\nlines, and a comma"}));
  EXPECT_EQ(recs[1].line, 2);
  EXPECT_EQ(recs[2].fields, (std::vector<std::string>{"R2", "plain"}));
  EXPECT_EQ(recs[2].line, 5);  // after the quoted line break and the blank line
  try {
    read_all("id\nR1\n\"open\nnever closed\n");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "t.csv:3: unterminated quoted field");
  }
}

TEST(Csv, WritesWhatReadsBackAndGuardsFormulas) {
  EXPECT_EQ(csv::field("R01"), "R01");
  EXPECT_EQ(csv::field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv::field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv::field("-73.95"), "-73.95");  // numbers are not formulas
  EXPECT_EQ(csv::field("=cmd|' /C calc'!A0"), "\"'=cmd|' /C calc'!A0\"");
  EXPECT_EQ(csv::field("@SUM(A1)"), "\"'@SUM(A1)\"");
  EXPECT_EQ(csv::field("+1+2"), "\"'+1+2\"");
  EXPECT_EQ(csv::quoted("plain"), "\"plain\"");
  EXPECT_EQ(csv::number(1.23456, 3), "1.235");
  EXPECT_EQ(csv::number(NAN), "");
  for (const std::string s : {"a,b", "x\"y", "two\nlines", " padded ", "", "plain"}) {
    const std::string row = csv::join({csv::field(s), csv::quoted(s), "1"});
    const auto recs = read_all(row + "\n");
    ASSERT_EQ(recs.size(), 1u) << row;
    EXPECT_EQ(recs[0].fields, (std::vector<std::string>{s, s, "1"})) << row;
  }
}

// A UTF-8 byte order mark (as Windows editors write it) is not part of the first column's name.
TEST(CsvReader, ByteOrderMarkIsSkipped) {
  std::istringstream in("\xEF\xBB\xBFsite_id,lat\ns1,35\n");
  csv::Reader r(in, "bom.csv");
  csv::Record rec;
  ASSERT_TRUE(r.next_header(rec));
  EXPECT_EQ(rec.fields[0], "site_id");
  ASSERT_TRUE(r.next(rec));
  EXPECT_EQ(rec.fields[0], "s1");
}

// Fields must be UTF-8 (they end up in JSON): RFC 3629's rules, located to line and column.
TEST(CsvReader, NonUtf8FieldsAreLocatedErrors) {
  const auto error_of = [](const std::string& text) -> std::string {
    std::istringstream in(text);
    csv::Reader r(in, "enc.csv");
    csv::Record rec;
    try {
      while (r.next(rec)) {
      }
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  // Accepted: 2-, 3- and 4-byte characters.
  EXPECT_EQ(error_of("id,name\na,Caf\xC3\xA9\nb,\xE6\xB8\x8B\xE8\xB0\xB7\nc,\xF0\x9F\x9B\xB0\n"),
            "");
  // Latin-1 e-acute, on line 3, column 2, the 4th character.
  EXPECT_EQ(error_of("id,name\na,ok\nb,Caf\xE9\n"),
            "enc.csv:3: column 2 is not UTF-8 text (byte 0xE9 at character 4): save the file "
            "as UTF-8");
  EXPECT_NE(error_of("x\n\xC0\xAF\n"), "");          // overlong '/'
  EXPECT_NE(error_of("x\n\xED\xA0\x80\n"), "");      // a UTF-16 surrogate
  EXPECT_NE(error_of("x\n\xF4\x90\x80\x80\n"), "");  // above U+10FFFF
  EXPECT_NE(error_of("x\nab\xE6\xB8\n"), "");        // cut short
  EXPECT_NE(error_of("x\n\x80\n"), "");              // a lone continuation byte
}

// A header's names are trimmed; a name given twice or an empty one is refused.
TEST(CsvReader, HeaderNamesAreUniqueAndNonEmpty) {
  const auto header_error = [](const std::string& text) -> std::string {
    std::istringstream in(text);
    csv::Reader r(in, "h.csv");
    csv::Record rec;
    try {
      r.next_header(rec);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(header_error("site_id, lat ,lon\n"), "");
  EXPECT_EQ(header_error("site_id,lat,lat\n"),
            "h.csv:1: column 'lat' is given twice (columns 2 and 3)");
  EXPECT_EQ(header_error("site_id, lat,lat \n"),
            "h.csv:1: column 'lat' is given twice (columns 2 and 3)");
  EXPECT_EQ(header_error("site_id,,lon\n"), "h.csv:1: column 2 has no name");
  std::istringstream in(" a ,b\n");
  csv::Reader r(in, "t.csv");
  csv::Record rec;
  ASSERT_TRUE(r.next_header(rec));
  EXPECT_EQ(rec.fields[0], "a");
}
