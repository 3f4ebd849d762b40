#include "canyon/city/height_text.hpp"

#include <cctype>
#include <cmath>
#include <string>

#include "canyon/core/numbers.hpp"

namespace canyon::city {

std::optional<double> parse_height_text(std::string_view text) {
  text = trim(text);
  if (text.empty()) return std::nullopt;
  // Split the numeric prefix from a unit suffix.
  std::size_t end = 0;
  while (end < text.size() && (std::isdigit(static_cast<unsigned char>(text[end])) ||
                               text[end] == '.' || text[end] == ',' || text[end] == '-' ||
                               text[end] == '+' || text[end] == 'e' || text[end] == 'E')) {
    ++end;
  }
  std::string number(text.substr(0, end));
  for (auto& c : number) {
    if (c == ',') c = '.';  // decimal comma
  }
  std::string unit(trim(text.substr(end)));
  for (auto& c : unit) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const auto value = parse_double(number);
  if (!value) return std::nullopt;
  double metres = *value;
  if (unit.empty() || unit == "m" || unit == "metre" || unit == "metres" || unit == "meter" ||
      unit == "meters") {
  } else if (unit == "ft" || unit == "feet" || unit == "'") {
    metres *= 0.3048;
  } else {
    return std::nullopt;
  }
  // Sentinels used by cadastral exports for "unknown".
  if (std::abs(*value) == 9999.0 || *value == 0.0 || metres < 0.0 || !std::isfinite(metres)) {
    return std::nullopt;
  }
  // No structure is 2 km tall (the tallest building is 828 m): such a value is a data error
  // (found by fuzzing: "1172727" was taken as a 1,173 km building).
  if (metres > kMaxPlausibleHeightM) return std::nullopt;
  return metres;
}

}  // namespace canyon::city
