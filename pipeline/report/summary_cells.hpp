#pragma once
// Table cells of the report from summary.json values (canyon validate): a number with fixed
// decimals, an interval, or a dash where summary.json has none (null, missing, not a number).

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace canyon::report {

inline std::string json_cell(const nlohmann::ordered_json& j, const char* key, int decimals) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return "&ndash;";
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", decimals, j[key].get<double>());
  return b;
}

// An interval [lo, hi] as "lo to hi" (2 decimals), or a dash.
inline std::string json_range_cell(const nlohmann::ordered_json& j, const char* key) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_array() || j[key].size() != 2 ||
      !j[key][0].is_number() || !j[key][1].is_number())
    return "&ndash;";
  char b[64];
  std::snprintf(b, sizeof b, "%.2f to %.2f", j[key][0].get<double>(), j[key][1].get<double>());
  return b;
}

}  // namespace canyon::report
