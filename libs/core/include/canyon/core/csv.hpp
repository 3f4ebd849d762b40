#pragma once
// The one CSV reader and writer of canyon (RFC 4180): manifests, point lists, validation sites,
// metrics and samples all go through it.
//
// Reading: fields are separated by commas; a field in double quotes may hold commas, line breaks
// and doubled quotes (""). Records end at LF or CRLF outside quotes. Each record carries the
// 1-based line it starts on, so errors name the file and line.
//
// Writing: a text field is quoted when it holds a comma, a quote, a line break or surrounding
// blanks, and is guarded against spreadsheet formula injection (OWASP "CSV Injection"): a text
// field starting with = + - @, a tab or a carriage return, that is not simply a number, is
// written with a leading apostrophe and in quotes, so spreadsheets show it as text.

#include <istream>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace canyon::csv {

struct Record {
  std::vector<std::string> fields;
  long line = 0;  // where the record starts (1-based)
};

class Reader {
 public:
  // Reads `path` (plain text); throws InputError(path, 0, "cannot open ...") when it cannot.
  explicit Reader(const std::string& path);
  // Reads from a stream; `source` names it in errors.
  Reader(std::istream& in, std::string source);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // The next record; false at the end. Blank lines are skipped. Throws InputError naming the
  // source and the record's first line for an unterminated quoted field or a quote inside an
  // unquoted field.
  //
  // A UTF-8 byte order mark at the start of the source is skipped. Fields must be UTF-8 text
  // (canyon writes them into JSON and GeoJSON): a byte sequence that is not (a Latin-1 accent,
  // say) is an InputError naming the line and column.
  bool next(Record& out);
  // The first record as a header: `next`, with its names trimmed of blanks (false for an empty
  // source); throws InputError for an empty name or a name given twice.
  bool next_header(Record& out);
  const std::string& source() const { return source_; }

 private:
  std::unique_ptr<std::istream> owned_;
  std::istream* in_;
  std::string source_;
  long line_ = 0;
};

// One record from one line of text (no line breaks inside quotes). Throws std::invalid_argument
// for an unterminated quoted field.
std::vector<std::string> parse_line(std::string_view line);

// A text field as written: quoted only where needed, formula-guarded (see above).
std::string field(std::string_view text);
// The same, always in quotes (columns whose cells are always quoted, e.g. free-text reasons).
std::string quoted(std::string_view text);
// Fixed-point text of a number; empty (an empty cell) for NaN and infinities.
std::string number(double value, int digits = 3);

// Fields joined by commas (each already formatted by field()/quoted()/number()), no newline.
std::string join(const std::vector<std::string>& fields);

}  // namespace canyon::csv
