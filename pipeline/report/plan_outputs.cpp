#include "plan_outputs.hpp"

#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "canyon/core/csv.hpp"
#include "canyon/core/error.hpp"
#include "canyon/core/numbers.hpp"
#include "json_document.hpp"

namespace canyon::report {

CsvRows read_csv_rows(const std::string& path) {
  CsvRows out;
  if (!std::filesystem::exists(path)) return out;
  csv::Reader in(path);
  csv::Record rec;
  if (!in.next(rec)) throw InputError(path, 0, "empty (no header)");
  const std::vector<std::string> columns = rec.fields;
  while (in.next(rec)) {
    if (rec.fields.size() != columns.size()) {
      throw InputError(path, rec.line,
                       std::to_string(rec.fields.size()) + " fields, the header has " +
                           std::to_string(columns.size()));
    }
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < columns.size(); ++i) row[columns[i]] = rec.fields[i];
    out.push_back(std::move(row));
  }
  return out;
}

std::vector<MetricsRow> read_metrics_csv(const std::string& path) {
  csv::Reader in(path);
  csv::Record rec;
  if (!in.next(rec)) throw InputError(path, 0, "empty (no header)");
  const std::vector<std::string> columns = rec.fields;
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < columns.size(); ++i) col[columns[i]] = i;
  std::vector<MetricsRow> out;
  while (in.next(rec)) {
    if (rec.fields.size() != columns.size()) {
      throw InputError(path, rec.line,
                       std::to_string(rec.fields.size()) + " fields, the header has " +
                           std::to_string(columns.size()));
    }
    const auto text = [&](const char* name) -> const std::string& {
      const auto it = col.find(name);
      if (it == col.end()) throw InputError(path, 1, std::string("no '") + name + "' column");
      return rec.fields[it->second];
    };
    const auto number = [&](const char* name) {
      const std::string& t = text(name);
      if (t.empty()) return static_cast<double>(NAN);
      const auto v = parse_double(t);
      if (!v) throw InputError(path, rec.line, std::string(name) + " '" + t + "' is not a number");
      return *v;
    };
    MetricsRow r;
    r.id = text("id");
    r.planner = text("planner");
    r.status = text("status");
    r.reason = text("reason");
    r.height_m = number("height_m");
    r.distance_m = number("distance_m");
    r.horizontal_m = number("horizontal_m");
    r.mean_error_m = number("mean_error_m");
    r.max_error_m = number("max_error_m");
    r.mean_cp = number("mean_cp");
    r.p_h = number("p_h");
    r.chosen = text("chosen") == "1";
    const double expanded = number("expanded");
    r.expanded = std::isfinite(expanded) ? static_cast<long>(expanded) : 0;
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<PlannedRoute> read_routes_geojson(const std::string& path) {
  const nlohmann::json doc = planner::read_json_document(path);
  std::vector<PlannedRoute> out;
  const auto& features = doc.value("features", nlohmann::json::array());
  for (std::size_t i = 0; i < features.size(); ++i) {
    const auto& f = features[i];
    try {
      PlannedRoute r;
      const auto& p = f.at("properties");
      r.id = p.at("id").get<std::string>();
      r.planner = p.at("planner").get<std::string>();
      r.slot = p.value("slot", "");
      r.height_m = p.at("height_m").get<double>();
      for (const auto& c : f.at("geometry").at("coordinates")) {
        r.lon.push_back(c.at(0).get<double>());
        r.lat.push_back(c.at(1).get<double>());
        r.h.push_back(c.size() > 2 ? c.at(2).get<double>() : r.height_m);
      }
      out.push_back(std::move(r));
    } catch (const nlohmann::json::exception& e) {
      throw InputError(path, 0, "feature " + std::to_string(i) + ": " + e.what());
    }
  }
  return out;
}

}  // namespace canyon::report
