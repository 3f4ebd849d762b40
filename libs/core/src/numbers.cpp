#include "canyon/core/numbers.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace canyon {

std::string_view trim(std::string_view text) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!text.empty() && blank(text.front())) text.remove_prefix(1);
  while (!text.empty() && blank(text.back())) text.remove_suffix(1);
  return text;
}

std::optional<double> parse_double(std::string_view field) {
  field = trim(field);
  if (field.empty()) return std::nullopt;
  char buffer[64];
  if (field.size() >= sizeof buffer) return std::nullopt;
  std::size_t n = 0;
  for (char c : field) buffer[n++] = (c == 'D' || c == 'd') ? 'e' : c;
  const char* begin = buffer;
  if (*begin == '+') ++begin;  // from_chars rejects a leading '+'
  double value = 0;
  auto [end, ec] = std::from_chars(begin, buffer + n, value);
  if (ec != std::errc() || end != buffer + n || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<long> parse_long(std::string_view field) {
  field = trim(field);
  if (!field.empty() && field.front() == '+') field.remove_prefix(1);
  if (field.empty()) return std::nullopt;
  long value = 0;
  auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (ec != std::errc() || end != field.data() + field.size()) return std::nullopt;
  return value;
}

std::string_view column(std::string_view line, std::size_t pos, std::size_t len) {
  if (pos >= line.size()) return {};
  return line.substr(pos, len);
}

std::optional<int> to_int(double value) {
  // Both bounds are exact in double; the open interval keeps the truncation in range.
  if (!(value > -2147483649.0 && value < 2147483648.0)) return std::nullopt;
  return static_cast<int>(value);
}

std::optional<int> to_int(long value) {
  if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max())
    return std::nullopt;
  return static_cast<int>(value);
}

}  // namespace canyon

namespace canyon {

std::string format_g(double value, int digits) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, value);
  return buf;
}

}  // namespace canyon
