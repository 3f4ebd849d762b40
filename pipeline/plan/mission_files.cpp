#include "mission_files.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "canyon/core/digest.hpp"
#include "canyon/core/markup.hpp"
#include "canyon/store/durable_file.hpp"

namespace canyon::planner {
namespace {
namespace fs = std::filesystem;

// MAVLink MAV_CMD and MAV_FRAME values, and QGroundControl's altitude modes (its .plan
// "AltitudeMode": 1 relative to home, 2 absolute).
constexpr int kCmdWaypoint = 16, kCmdLand = 21, kCmdTakeoff = 22;
constexpr int kFrameGlobal = 0, kFrameGlobalRelativeAlt = 3;
constexpr int kQgcAltRelative = 1, kQgcAltAbsolute = 2;
constexpr int kAutopilotPx4 = 12, kMavTypeQuadrotor = 2;

struct Item {
  int command = kCmdWaypoint;
  double lat = 0, lon = 0, alt = 0;
};

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

double ground_or_zero(const SlotLayers& L, plan::Cell c) {
  return ground_at(L, c).value_or(0.0);
}

}  // namespace

void parse_mission_formats(const std::string& list, MissionOptions& o) {
  std::stringstream in(list);
  std::string word;
  while (std::getline(in, word, ',')) {
    if (word == "qgc") {
      o.qgc = true;
    } else if (word == "wpl") {
      o.wpl = true;
    } else if (word == "kml") {
      o.kml = true;
    } else {
      throw std::invalid_argument("--mission: unknown format '" + word +
                                  "' (qgc, wpl, kml, comma-separated)");
    }
  }
}

std::string mission_file_stem(const std::string& id, const std::string& planner) {
  std::string safe;
  bool changed = id.empty();
  for (char c : id) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ||
                    (c == '.' && !safe.empty());
    safe += ok ? c : '_';
    changed = changed || !ok;
  }
  if (safe.size() > 80) {
    safe.resize(80);
    changed = true;
  }
  // '~' never survives the filter above: a changed name cannot equal an unchanged one.
  if (changed) safe += "~" + sha256_hex(id).substr(0, 8);
  return safe + "_" + planner;
}

void write_mission_files(const std::string& dir, const MissionOptions& o, const std::string& id,
                         const std::string& planner, const SlotLayers& L, const MissionPath& path,
                         const geo::CoordinateTransform& to_wgs, const Endpoints& ends,
                         plan::Cell start, plan::Cell dest, std::optional<double> undulation_m) {
  const bool amsl_known = undulation_m.has_value() && !L.ground_vertical.empty() && L.ground_known;
  if (o.amsl && !amsl_known)
    throw std::invalid_argument(
        L.ground_vertical.empty() || !undulation_m
            ? "--mission-altitude amsl: the store does not record its ground's vertical "
              "reference (map it again with this canyon)"
            : "--mission-altitude amsl: the store's ground is a flat assumption (no DEM, no "
              "ground elevations in the buildings, no ground_m): heights above sea level would "
              "be guesses; use --mission-altitude relative, or map with the ground");
  // Orthometric = value in the ground's reference less N where that reference is the ellipsoid.
  const double to_msl = amsl_known && L.ground_vertical == "ellipsoidal" ? -*undulation_m : 0.0;
  const double home_ground = ground_or_zero(L, start);
  // Per waypoint: the ground under it and the surface flown there (ground + flight height, or
  // the layer's fixed altitude), in the ground band's reference.
  std::vector<double> grounds, surfaces;
  for (const MissionPoint& p : path.points) {
    const SlotLayer& layer = L.layers[static_cast<std::size_t>(p.layer)];
    const plan::Cell c{static_cast<int>(std::floor(p.at.x)), static_cast<int>(std::floor(p.at.y))};
    grounds.push_back(ground_or_zero(L, c));
    surfaces.push_back(layer.elevation_m ? *layer.elevation_m : grounds.back() + layer.height_m);
  }
  const auto lonlat = [&](double x, double y) { return to_wgs.apply({x, y}); };
  const auto alt = [&](double in_ground_reference) {
    return o.amsl ? in_ground_reference + to_msl : in_ground_reference - home_ground;
  };

  // Take-off at the start to the first waypoint's altitude, the waypoints, landing.
  std::vector<Item> items;
  const geo::XY home = lonlat(ends.start_x, ends.start_y);
  const geo::XY land = lonlat(ends.dest_x, ends.dest_y);
  items.push_back({kCmdTakeoff, home.y, home.x, alt(surfaces.empty() ? home_ground : surfaces[0])});
  for (std::size_t k = 0; k < path.points.size(); ++k) {
    const geo::XY ll =
        lonlat(L.left + path.points[k].at.x * L.pixel, L.top - path.points[k].at.y * L.pixel);
    items.push_back({kCmdWaypoint, ll.y, ll.x, alt(surfaces[k])});
  }
  items.push_back({kCmdLand, land.y, land.x, alt(ground_or_zero(L, dest))});
  const double home_amsl = home_ground + to_msl;
  const int frame = o.amsl ? kFrameGlobal : kFrameGlobalRelativeAlt;
  const std::string stem = (fs::path(dir) / mission_file_stem(id, planner)).string();

  if (o.qgc) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (std::size_t k = 0; k < items.size(); ++k) {
      const Item& it = items[k];
      list.push_back({{"AMSLAltAboveTerrain", nullptr},
                      {"Altitude", it.alt},
                      {"AltitudeMode", o.amsl ? kQgcAltAbsolute : kQgcAltRelative},
                      {"autoContinue", true},
                      {"command", it.command},
                      {"doJumpId", k + 1},
                      {"frame", frame},
                      {"params", {0, 0, 0, nullptr, it.lat, it.lon, it.alt}},
                      {"type", "SimpleItem"}});
    }
    nlohmann::ordered_json plan = {
        {"fileType", "Plan"},
        {"geoFence",
         {{"circles", nlohmann::ordered_json::array()},
          {"polygons", nlohmann::ordered_json::array()},
          {"version", 2}}},
        {"groundStation", "QGroundControl"},
        {"mission",
         {{"cruiseSpeed", 15},
          {"firmwareType", kAutopilotPx4},
          {"globalPlanAltitudeMode", o.amsl ? kQgcAltAbsolute : kQgcAltRelative},
          {"hoverSpeed", 5},
          {"items", list},
          {"plannedHomePosition", {home.y, home.x, home_amsl}},
          {"vehicleType", kMavTypeQuadrotor},
          {"version", 2}}},
        {"rallyPoints", {{"points", nlohmann::ordered_json::array()}, {"version", 2}}},
        {"version", 1}};
    store::write_file_durably(stem + ".plan", plan.dump(2) + "\n");
  }
  if (o.wpl) {
    // Line 0 is the home position (MAV_FRAME_GLOBAL, AMSL); tab-separated, 12 columns. Param 4
    // (yaw) is NaN, "keep the current heading mode", as the .plan's null: 0 would make PX4 face
    // north at every waypoint.
    std::ostringstream w;
    w << "QGC WPL 110\n";
    w << "0\t1\t" << kFrameGlobal << '\t' << kCmdWaypoint << "\t0\t0\t0\t0\t" << fixed(home.y, 8)
      << '\t' << fixed(home.x, 8) << '\t' << fixed(home_amsl, 3) << "\t1\n";
    for (std::size_t k = 0; k < items.size(); ++k) {
      const Item& it = items[k];
      w << k + 1 << "\t0\t" << frame << '\t' << it.command << "\t0\t0\t0\tnan\t" << fixed(it.lat, 8)
        << '\t' << fixed(it.lon, 8) << '\t' << fixed(it.alt, 3) << "\t1\n";
    }
    store::write_file_durably(stem + ".waypoints", w.str());
  }
  if (o.kml) {
    // The flown line: home on the ground, the waypoints, the destination on the ground.
    std::ostringstream coords;
    const auto kml_alt = [&](double in_ground_reference, double ground) {
      return amsl_known ? in_ground_reference + to_msl : in_ground_reference - ground;
    };
    coords << fixed(home.x, 8) << ',' << fixed(home.y, 8) << ','
           << fixed(kml_alt(home_ground, home_ground), 3);
    for (std::size_t k = 1; k + 1 < items.size(); ++k) {
      coords << ' ' << fixed(items[k].lon, 8) << ',' << fixed(items[k].lat, 8) << ','
             << fixed(kml_alt(surfaces[k - 1], grounds[k - 1]), 3);
    }
    const double dest_ground = ground_or_zero(L, dest);
    coords << ' ' << fixed(land.x, 8) << ',' << fixed(land.y, 8) << ','
           << fixed(kml_alt(dest_ground, dest_ground), 3);
    std::ostringstream k;
    k << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n  <name>"
      << escape_markup(id + " " + planner) << "</name>\n  <Placemark>\n    <name>"
      << escape_markup(id) << "</name>\n    <description>" << escape_markup(planner) << " route, "
      << path.points.size() << " waypoints, mean CP " << fixed(path.mean_cp, 3)
      << "</description>\n    <LineString>\n      <altitudeMode>"
      << (amsl_known ? "absolute" : "relativeToGround") << "</altitudeMode>\n      <coordinates>"
      << coords.str() << "</coordinates>\n    </LineString>\n  </Placemark>\n</Document>\n</kml>\n";
    store::write_file_durably(stem + ".kml", k.str());
  }
}

}  // namespace canyon::planner
