#include "sites_csv.hpp"

#include <cmath>
#include <set>
#include <stdexcept>

#include "canyon/core/csv.hpp"
#include "canyon/core/error.hpp"
#include "canyon/core/numbers.hpp"

namespace canyon::validate {

Sites read_sites(const std::string& path) {
  Sites out;
  out.path = path;
  csv::Reader in(path);
  csv::Record rec;
  if (!in.next_header(rec)) throw InputError(path, 1, "empty (no header)");
  int id = -1, lat = -1, lon = -1, agl = -1, cls = -1, from = -1, to = -1;
  std::vector<int> carried;
  for (int i = 0; i < static_cast<int>(rec.fields.size()); ++i) {
    const std::string name(trim(rec.fields[static_cast<std::size_t>(i)]));
    if (name == "site_id")
      id = i;
    else if (name == "lat")
      lat = i;
    else if (name == "lon")
      lon = i;
    else if (name == "height_agl_m")
      agl = i;
    else if (name == "class")
      cls = i;
    else {
      if (name == "from") from = i;
      if (name == "to") to = i;
      carried.push_back(i), out.carried_columns.push_back(name);
    }
  }
  for (const auto& [name, index] : {std::pair{"site_id", id}, {"lat", lat}, {"lon", lon}}) {
    if (index < 0) throw InputError(path, rec.line, std::string("no '") + name + "' column");
  }
  std::set<std::string> seen;
  while (in.next(rec)) {
    const auto field = [&](int i) -> std::string {
      return i >= 0 && static_cast<std::size_t>(i) < rec.fields.size()
                 ? std::string(trim(rec.fields[static_cast<std::size_t>(i)]))
                 : std::string();
    };
    const auto number = [&](int i, const char* name, double lo, double hi) {
      const std::string text = field(i);
      const auto v = parse_double(text);
      if (!v || !(*v >= lo && *v <= hi))
        throw InputError(path, rec.line,
                         std::string("column '") + name + "': '" + text + "' is not a number in [" +
                             format_g(lo, 6) + ", " + format_g(hi, 6) + "]");
      return *v;
    };
    Site s;
    s.line = rec.line;
    s.id = field(id);
    if (s.id.empty()) throw InputError(path, rec.line, "column 'site_id' is empty");
    if (!seen.insert(s.id).second)
      throw InputError(path, rec.line, "duplicate site_id '" + s.id + "'");
    s.lat = number(lat, "lat", -90, 90);
    s.lon = number(lon, "lon", -180, 180);
    if (agl >= 0 && !field(agl).empty()) s.height_agl_m = number(agl, "height_agl_m", 0, 1000);
    s.cls = cls >= 0 ? field(cls) : "";
    const auto time = [&](int i, const char* name) -> std::optional<geo::GpsTime> {
      const std::string text = field(i);
      if (text.empty()) return std::nullopt;
      try {
        return geo::parse_iso8601(text);
      } catch (const std::invalid_argument& e) {
        throw InputError(path, rec.line, std::string("column '") + name + "': " + e.what());
      }
    };
    s.from = time(from, "from");
    s.to = time(to, "to");
    if (s.from.has_value() != s.to.has_value())
      throw InputError(path, rec.line,
                       "give both 'from' and 'to' for the site's own window, or neither");
    if (s.from && *s.to - *s.from < 0) throw InputError(path, rec.line, "'to' is before 'from'");
    for (int i : carried) s.carried.push_back(field(i));
    out.sites.push_back(std::move(s));
  }
  if (out.sites.empty()) throw InputError(path, rec.line, "no sites");
  return out;
}

}  // namespace canyon::validate
