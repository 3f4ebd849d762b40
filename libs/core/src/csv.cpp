#include "canyon/core/csv.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "canyon/core/error.hpp"
#include "canyon/core/numbers.hpp"

namespace canyon::csv {
namespace {

bool is_blank(std::string_view s) {
  return s.find_first_not_of(" \t\r") == std::string_view::npos;
}

// Splits `text` (one or more physical lines of one record) into fields. Returns false when a
// quoted field is still open at the end (the record continues on the next line).
bool split(std::string_view text, std::vector<std::string>& out, std::string& problem) {
  out.assign(1, std::string());
  bool quoted = false, was_quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back() += c;
      }
    } else if (c == ',') {
      out.emplace_back();
      was_quoted = false;
    } else if (c == '\r' && i + 1 == text.size()) {
      // CRLF line end
    } else if (was_quoted) {
      // Blanks after the closing quote are dropped; anything else is malformed.
      if (c != ' ' && c != '\t') {
        problem = "text after a closing quote";
        return true;
      }
    } else if (c == '"') {
      if (!is_blank(out.back())) {
        problem = "a quote inside an unquoted field (quote the whole field and double the quote)";
        return true;
      }
      out.back().clear();  // blanks before the opening quote are not part of the field
      quoted = was_quoted = true;
    } else {
      out.back() += c;
    }
  }
  return !quoted;
}

bool needs_guard(std::string_view text) {
  if (text.empty()) return false;
  const char c = text.front();
  if (c != '=' && c != '+' && c != '-' && c != '@' && c != '\t' && c != '\r') return false;
  return !parse_double(text).has_value();  // "-73.95" stays a number
}

std::string quote(std::string_view text) {
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + '"';
}

// Where `s` stops being UTF-8 (RFC 3629: no overlong forms, no surrogates, at most U+10FFFF),
// or npos.
std::size_t invalid_utf8_at(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t n = 0;
    unsigned lo = 0x80, hi = 0xBF;
    if (c < 0x80) {
      ++i;
      continue;
    } else if (c >= 0xC2 && c <= 0xDF) {
      n = 1;
    } else if (c >= 0xE0 && c <= 0xEF) {
      n = 2;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      n = 3;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return i;
    }
    for (std::size_t k = 1; k <= n; ++k) {
      if (i + k >= s.size()) return i;
      const auto d = static_cast<unsigned char>(s[i + k]);
      const unsigned first_lo = k == 1 ? lo : 0x80, first_hi = k == 1 ? hi : 0xBF;
      if (d < first_lo || d > first_hi) return i;
    }
    i += n + 1;
  }
  return std::string_view::npos;
}

}  // namespace

Reader::Reader(const std::string& path)
    : owned_(std::make_unique<std::ifstream>(path, std::ios::binary)),
      in_(owned_.get()),
      source_(path) {
  if (!*owned_) throw InputError(path, 0, "cannot open");
}

Reader::Reader(std::istream& in, std::string source) : in_(&in), source_(std::move(source)) {}

Reader::~Reader() = default;

bool Reader::next(Record& out) {
  std::string text, line, problem;
  for (;;) {
    if (!std::getline(*in_, line)) {
      if (text.empty()) return false;
      throw InputError(source_, out.line, "unterminated quoted field");
    }
    ++line_;
    // A byte order mark (Windows editors write one) is not part of the first field.
    if (line_ == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
    if (text.empty()) {
      if (is_blank(line)) continue;
      out.line = line_;
      text = line;
    } else {
      text += '\n';
      text += line;
    }
    if (split(text, out.fields, problem)) break;
  }
  if (!problem.empty()) throw InputError(source_, out.line, problem);
  for (std::size_t k = 0; k < out.fields.size(); ++k) {
    const std::size_t at = invalid_utf8_at(out.fields[k]);
    if (at == std::string_view::npos) continue;
    char byte[8];
    std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned char>(out.fields[k][at]));
    throw InputError(source_, out.line,
                     "column " + std::to_string(k + 1) + " is not UTF-8 text (byte " + byte +
                         " at character " + std::to_string(at + 1) + "): save the file as UTF-8");
  }
  return true;
}

bool Reader::next_header(Record& out) {
  if (!next(out)) return false;
  for (std::size_t k = 0; k < out.fields.size(); ++k) {
    std::string& name = out.fields[k];
    name = std::string(trim(name));
    if (name.empty())
      throw InputError(source_, out.line, "column " + std::to_string(k + 1) + " has no name");
    for (std::size_t j = 0; j < k; ++j)
      if (out.fields[j] == name)
        throw InputError(source_, out.line,
                         "column '" + name + "' is given twice (columns " + std::to_string(j + 1) +
                             " and " + std::to_string(k + 1) + ")");
  }
  return true;
}

std::vector<std::string> parse_line(std::string_view line) {
  std::vector<std::string> out;
  std::string problem;
  if (!split(line, out, problem)) throw std::invalid_argument("unterminated quoted field");
  if (!problem.empty()) throw std::invalid_argument(problem);
  return out;
}

std::string field(std::string_view text) {
  if (needs_guard(text)) return quote("'" + std::string(text));
  const bool special = text.find_first_of(",\"\r\n") != std::string_view::npos ||
                       (!text.empty() && (text.front() == ' ' || text.back() == ' '));
  return special ? quote(text) : std::string(text);
}

std::string quoted(std::string_view text) {
  return needs_guard(text) ? quote("'" + std::string(text)) : quote(text);
}

std::string number(double v, int digits) {
  if (!std::isfinite(v)) return "";
  char b[40];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

std::string join(const std::vector<std::string>& fields) {
  std::string out;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i) out += ',';
    out += fields[i];
  }
  return out;
}

}  // namespace canyon::csv
