#include "plan_outputs.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "json_document.hpp"

namespace canyon::report {

std::vector<std::string> parse_csv_record(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else if (c != '\r') {
      out.back() += c;
    }
  }
  if (quoted) throw std::invalid_argument("unterminated quoted field");
  return out;
}

MetricsTable read_metrics_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  MetricsTable t;
  std::string line;
  long n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    std::vector<std::string> cells;
    try {
      cells = parse_csv_record(line);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(path + ":" + std::to_string(n) + ": " + e.what());
    }
    if (t.columns.empty()) {
      t.columns = cells;
      continue;
    }
    if (cells.size() != t.columns.size()) {
      throw std::runtime_error(path + ":" + std::to_string(n) + ": " +
                               std::to_string(cells.size()) + " fields, the header has " +
                               std::to_string(t.columns.size()));
    }
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < cells.size(); ++k) row[t.columns[k]] = cells[k];
    t.rows.push_back(std::move(row));
  }
  if (t.columns.empty()) throw std::runtime_error(path + ": empty (no header)");
  return t;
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
      throw std::runtime_error(path + ": feature " + std::to_string(i) + ": " + e.what());
    }
  }
  return out;
}

}  // namespace canyon::report
