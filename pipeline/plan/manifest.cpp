#include "manifest.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <unordered_map>

#include "canyon/core/csv.hpp"
#include "canyon/core/error.hpp"
#include "canyon/core/numbers.hpp"
#include "canyon/geo/time.hpp"
#include "json_document.hpp"

namespace canyon::planner {
namespace {

// "T" (an instant) or "T1/T2" (an ISO 8601 interval: depart at the best slot in [T1, T2)).
void parse_departure(const std::string& text, Request& r) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) {
    r.departure_utc = geo::format_iso8601(geo::parse_iso8601(text));
    return;
  }
  const geo::GpsTime a = geo::parse_iso8601(text.substr(0, slash));
  const geo::GpsTime b = geo::parse_iso8601(text.substr(slash + 1));
  if (!(a < b)) {
    throw std::invalid_argument("departure window '" + text + "' does not end after it starts");
  }
  r.departure_utc = geo::format_iso8601(a);
  r.departure_end_utc = geo::format_iso8601(b);
  r.departure_window = r.departure_utc + "/" + *r.departure_end_utc;
}

double number(const std::string& text, const char* column, double lo, double hi) {
  const std::optional<double> parsed = parse_double(text);
  if (!parsed) throw std::invalid_argument(std::string(column) + " '" + text + "' is not a number");
  const double v = *parsed;
  if (v < lo || v > hi) {
    throw std::invalid_argument(std::string(column) + " " + text + " is outside [" +
                                std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return v;
}

}  // namespace

namespace {

// The header's columns; throws InputError when a required one is missing.
std::map<std::string, std::size_t> manifest_columns(const std::string& path, csv::Record& rec) {
  for (auto& f : rec.fields) f = std::string(trim(f));
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < rec.fields.size(); ++i) col[rec.fields[i]] = i;
  for (const char* need : {"id", "start_lat", "start_lon", "dest_lat", "dest_lon", "departure"}) {
    if (!col.count(need))
      throw InputError(path, rec.line, std::string("the header has no '") + need + "' column");
  }
  return col;
}

// One data row as a request (with `error` set when it cannot be used).
Request request_of(const std::string& path, const std::map<std::string, std::size_t>& col,
                   std::size_t header_size, const csv::Record& rec) {
  const long n = rec.line;
  const auto& cells = rec.fields;
  Request r;
  r.line = n;
  r.where = path + ":" + std::to_string(n);
  const auto get = [&](const char* name) -> std::string {
    const auto it = col.find(name);
    if (it == col.end() || it->second >= cells.size()) return "";
    return cells[it->second];
  };
  r.id = get("id");
  if (r.id.empty()) r.id = "line-" + std::to_string(n);
  try {
    if (cells.size() < header_size)
      throw std::invalid_argument("row has " + std::to_string(cells.size()) +
                                  " columns, the header " + std::to_string(header_size));
    r.start_lat = number(get("start_lat"), "start_lat", -90, 90);
    r.start_lon = number(get("start_lon"), "start_lon", -180, 180);
    r.dest_lat = number(get("dest_lat"), "dest_lat", -90, 90);
    r.dest_lon = number(get("dest_lon"), "dest_lon", -180, 180);
    parse_departure(get("departure"), r);
    if (!get("ka").empty()) r.ka = number(get("ka"), "ka", 0, 1);
    if (!get("max_height_m").empty())
      r.max_height_m = number(get("max_height_m"), "max_height_m", 0, 10000);
  } catch (const std::exception& e) {
    r.error = path + ":" + std::to_string(n) + ": " + e.what();
  }
  return r;
}

}  // namespace

struct ManifestReader::Impl {
  std::string path;
  // CSV
  std::unique_ptr<csv::Reader> csv;
  std::map<std::string, std::size_t> columns;
  std::size_t header_size = 0;
  bool broken = false;  // an unterminated quote ended the file
  // GeoJSON
  std::vector<Request> parsed;
  std::size_t next = 0;
  // Every id so far and where it was first given: a second request with the same id fails
  // (its outputs, mission files among them, would replace the first's).
  std::unordered_map<std::string, std::string> seen;

  // The checks of an id that span requests or that every source shares.
  void check_id(Request& r) {
    if (!r.error.empty()) return;
    for (std::size_t i = 0; i < r.id.size(); ++i) {
      const auto c = static_cast<unsigned char>(r.id[i]);
      // XML 1.0 has no character for C0 controls but tab, line feed and carriage return
      // (a quoted CSV id may hold a line break: RFC 4180).
      if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') {
        char b[8];
        std::snprintf(b, sizeof b, "0x%02X", c);
        // XML (the KML mission files) cannot hold them, escaped or not.
        r.error = r.where + ": the id has a control character (byte " + b + " at character " +
                  std::to_string(i + 1) + ")";
        return;
      }
    }
    const auto [it, fresh] = seen.emplace(r.id, r.where);
    if (!fresh) r.error = r.where + ": duplicate id '" + r.id + "' (first at " + it->second + ")";
  }

  bool next_csv(std::vector<Request>& out, std::size_t max) {
    csv::Record rec;
    while (out.size() < max && !broken) {
      try {
        if (!csv->next(rec)) break;
      } catch (const InputError& e) {
        // An unterminated quote swallows the rest of the file: that request fails, the others
        // before it stand.
        Request r;
        r.line = e.line();
        r.where = path + ":" + std::to_string(e.line());
        r.id = "line-" + std::to_string(e.line());
        r.error = e.what();
        out.push_back(r);
        broken = true;
        break;
      }
      for (auto& f : rec.fields) f = std::string(trim(f));
      if (!rec.fields.empty() && !rec.fields[0].empty() && rec.fields[0][0] == '#') continue;
      out.push_back(request_of(path, columns, header_size, rec));
    }
    return !out.empty();
  }
};

ManifestReader::ManifestReader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  const auto ext = std::filesystem::path(path).extension().string();
  if (ext == ".geojson" || ext == ".json") {
    impl_->parsed = read_manifest_geojson(path);
    return;
  }
  impl_->csv = std::make_unique<csv::Reader>(path);
  csv::Record header;
  if (!impl_->csv->next_header(header)) throw InputError(path, 1, "empty manifest");
  impl_->columns = manifest_columns(path, header);
  impl_->header_size = header.fields.size();
}

ManifestReader::~ManifestReader() = default;

bool ManifestReader::next(std::vector<Request>& out, std::size_t max) {
  out.clear();
  if (impl_->csv) {
    impl_->next_csv(out, max);
  } else {
    while (out.size() < max && impl_->next < impl_->parsed.size())
      out.push_back(std::move(impl_->parsed[impl_->next++]));
  }
  for (Request& r : out) impl_->check_id(r);
  return !out.empty();
}

std::vector<Request> read_manifest_csv(const std::string& path) {
  return read_manifest(path);
}

std::vector<Request> read_manifest_geojson(const std::string& path) {
  const nlohmann::json doc = read_json_document(path, "the manifest");
  if (!doc.is_object() || doc.value("type", "") != "FeatureCollection" ||
      !doc.contains("features") || !doc["features"].is_array()) {
    throw InputError(path, 0, "expected a GeoJSON FeatureCollection");
  }
  std::vector<Request> out;
  long n = 0;
  for (const auto& f : doc["features"]) {
    ++n;
    Request r;
    r.line = n;
    r.where = path + ": feature " + std::to_string(n);
    try {
      const auto& props = f.contains("properties") && f["properties"].is_object()
                              ? f["properties"]
                              : nlohmann::json::object();
      if (props.contains("id")) {
        r.id = props["id"].is_string() ? props["id"].get<std::string>() : props["id"].dump();
      } else {
        r.id = "feature-" + std::to_string(n);
      }
      if (!f.contains("geometry") || !f["geometry"].is_object())
        throw std::invalid_argument("no geometry");
      const auto& g = f["geometry"];
      const std::string type = g.value("type", "");
      if (type != "LineString" && type != "MultiPoint")
        throw std::invalid_argument("geometry must be a LineString or a MultiPoint, not '" + type +
                                    "'");
      const auto& c = g.at("coordinates");
      if (!c.is_array() || c.size() < 2) throw std::invalid_argument("needs two positions");
      const auto pos = [&](const nlohmann::json& p, const char* what, double& lat, double& lon) {
        if (!p.is_array() || p.size() < 2 || !p[0].is_number() || !p[1].is_number())
          throw std::invalid_argument(std::string(what) + " is not a [lon, lat] position");
        lon = number(p[0].dump(), "longitude", -180, 180);
        lat = number(p[1].dump(), "latitude", -90, 90);
      };
      pos(c.front(), "the start", r.start_lat, r.start_lon);
      pos(c.back(), "the destination", r.dest_lat, r.dest_lon);
      if (!props.contains("departure") || !props["departure"].is_string())
        throw std::invalid_argument("no 'departure' property (ISO 8601 instant or START/END)");
      parse_departure(props["departure"].get<std::string>(), r);
      if (props.contains("ka")) r.ka = number(props["ka"].dump(), "ka", 0, 1);
      if (props.contains("max_height_m"))
        r.max_height_m = number(props["max_height_m"].dump(), "max_height_m", 0, 10000);
    } catch (const std::exception& e) {
      r.error = path + ": feature " + std::to_string(n) + " (" + r.id + "): " + e.what();
    }
    out.push_back(r);
  }
  return out;
}

std::vector<Request> read_manifest(const std::string& path) {
  ManifestReader reader(path);
  std::vector<Request> all, chunk;
  while (reader.next(chunk, 4096))
    for (auto& r : chunk) all.push_back(std::move(r));
  return all;
}

}  // namespace canyon::planner
