// canyon probe: one receiver point, every satellite: line of sight, blocking building and the
// shortest wall reflection.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "canyon/city/city_model.hpp"
#include "canyon/core/error.hpp"
#include "canyon/gnss/nav_file.hpp"
#include "canyon/gnss/sky.hpp"
#include "canyon/raytrace/engine.hpp"
#include "canyon/raytrace/scene_frame.hpp"
#include "city_options.hpp"
#include "cli_support.hpp"
#include "commands.hpp"

namespace canyon::cli {
namespace {

struct ProbeOptions {
  std::vector<std::string> buildings;
  CityLoadFlags load;
  std::vector<std::string> nav;
  std::string time, at, engine = "fast", format = "table";
  bool agl = false;
  double ground_height_m = 0.0;
  double mask_deg = 0.0;
};

int run_probe(const ProbeOptions& o) {
  geo::GpsTime t;
  geo::Geodetic at;
  try {
    t = geo::parse_iso8601(o.time);
    at = parse_lat_lon_height(o.at);
  } catch (const std::invalid_argument& e) {
    std::cerr << "canyon probe: error: " << e.what() << '\n';
    return kExitUsage;
  }
  city::CityModel model;
  gnss::NavigationSet nav;
  try {
    model = city::load_city(o.buildings, o.load.to_options());
    for (const auto& f : o.nav) gnss::load_nav_file(nav, f, t);
  } catch (const InputError& e) {
    std::cerr << "canyon probe: error: " << e.what() << '\n';
    return kExitBadInput;
  }
  nav.finalize();

  // Scene z is elevation in the city model's datum: its ground is at ellipsoidal height
  // --ground-height. --agl heights are above that ground.
  const double z0 = o.ground_height_m - model.ground_elevation_m;
  const geo::CoordinateTransform to_crs(geo::Crs::wgs84(), model.crs);
  const geo::XY xy = to_crs.apply({at.lon_deg(), at.lat_deg()});
  const double z = o.agl ? model.ground_elevation_m + at.height_m : at.height_m - z0;
  const raytrace::SceneFrame frame(model.crs, xy.x, xy.y, z0);
  const raytrace::Scene scene(model);
  const auto engine = o.engine == "reference" ? raytrace::make_reference_engine(scene)
                                              : raytrace::make_fast_engine(scene);
  const raytrace::Vec3 receiver(xy.x, xy.y, z);
  const geo::Geodetic receiver_geo = frame.to_geodetic(receiver);

  gnss::SkyQuery q;
  q.time = t;
  q.observer = receiver_geo;
  q.mask_deg = o.mask_deg;
  const gnss::Sky sky = gnss::compute_sky(nav, q);

  nlohmann::ordered_json out;
  out["receiver"] = {
      {"lat", receiver_geo.lat_deg()},
      {"lon", receiver_geo.lon_deg()},
      {"h", receiver_geo.height_m},
      {"h_agl", z - model.ground_elevation_m},
      {"x", xy.x},
      {"y", xy.y},
      {"crs", model.crs.epsg() ? "EPSG:" + std::to_string(*model.crs.epsg()) : model.crs.name()},
      {"time_utc", geo::format_iso8601(t)},
      {"engine", engine->name()}};
  auto& sats = out["satellites"] = nlohmann::ordered_json::array();
  bool inside = false;
  for (const auto& s : sky.satellites) {
    const raytrace::TraceResult r = engine->trace(receiver, frame.from_ecef(*s.apparent_position));
    if (r.receiver_inside) {
      inside = true;
      break;
    }
    nlohmann::ordered_json j;
    j["sat"] = s.sat.to_string();
    j["az_deg"] = s.look->azimuth_rad * geo::kRadToDeg;
    j["el_deg"] = s.look->elevation_rad * geo::kRadToDeg;
    j["class"] = raytrace::to_string(r.cls);
    j["direct_blocked_by"] =
        r.blocked_by >= 0
            ? nlohmann::ordered_json(
                  model
                      .buildings[static_cast<std::size_t>(
                          scene.prisms()[static_cast<std::size_t>(r.blocked_by)].building)]
                      .id)
            : nlohmann::ordered_json(nullptr);
    if (r.reflection) {
      const auto& wall = scene.walls()[static_cast<std::size_t>(r.reflection->wall)];
      const auto& b = model.buildings[static_cast<std::size_t>(
          scene.prisms()[static_cast<std::size_t>(wall.prism)].building)];
      const geo::Geodetic p = frame.to_geodetic(r.reflection->point);
      j["reflection"] = {{"building", b.id},
                         {"edge", wall.edge},
                         {"point", {{"lat", p.lat_deg()}, {"lon", p.lon_deg()}, {"h", p.height_m}}},
                         {"extra_path_m", r.reflection->extra_path_m}};
    } else {
      j["reflection"] = nullptr;
    }
    sats.push_back(j);
  }
  if (inside) {
    std::cerr << "canyon probe: error: the receiver (" << o.at
              << ") is inside a building at that height\n";
    return kExitBadInput;
  }
  if (o.format == "json") {
    std::cout << out.dump(2) << '\n';
    return kExitOk;
  }
  std::printf("receiver %.7f, %.7f, h %.2f m (%.2f m above ground), %s, engine %s\n",
              receiver_geo.lat_deg(), receiver_geo.lon_deg(), receiver_geo.height_m,
              z - model.ground_elevation_m, geo::format_iso8601(t).c_str(), engine->name());
  std::printf("%-4s %7s %6s %-9s %-22s %-22s %5s %12s\n", "sat", "az_deg", "el_deg", "class",
              "blocked_by", "reflector", "edge", "extra_m");
  for (const auto& j : sats) {
    const bool refl = !j["reflection"].is_null();
    std::printf(
        "%-4s %7.2f %6.2f %-9s %-22s %-22s %5s %12s\n", j["sat"].get<std::string>().c_str(),
        j["az_deg"].get<double>(), j["el_deg"].get<double>(), j["class"].get<std::string>().c_str(),
        j["direct_blocked_by"].is_null() ? "-" : j["direct_blocked_by"].get<std::string>().c_str(),
        refl ? j["reflection"]["building"].get<std::string>().c_str() : "-",
        refl ? std::to_string(j["reflection"]["edge"].get<int>()).c_str() : "-",
        refl ? std::to_string(j["reflection"]["extra_path_m"].get<double>()).c_str() : "-");
  }
  return kExitOk;
}

}  // namespace

void register_probe(CLI::App& app, int& result) {
  auto o = std::make_shared<ProbeOptions>();
  CLI::App* c = app.add_subcommand(
      "probe", "One receiver point, all satellites: LOS/MULTIPATH/NLOS/BLOCKED and reflections");
  c->add_option("--buildings", o->buildings, "Building source(s) (any OGR format)")->required();
  add_city_load_flags(*c, o->load);
  c->add_option("--nav", o->nav, "Navigation file(s): RINEX nav, YUMA, SEM")->required();
  c->add_option("--time", o->time, "Instant, ISO 8601 with a scale (…Z, +hh:mm, ' GPST')")
      ->required();
  c->add_option("--at", o->at,
                "Receiver LAT,LON,H (H above the ellipsoid, or with --agl above ground)")
      ->required();
  c->add_flag("--agl", o->agl, "H in --at is metres above the local ground");
  c->add_option("--ground-height", o->ground_height_m,
                "Ellipsoidal height of the model's ground datum [m] (default 0)");
  c->add_option("--mask", o->mask_deg, "Elevation mask [deg]")->check(CLI::Range(-90.0, 90.0));
  c->add_option("--engine", o->engine, "Ray-tracing engine")
      ->check(CLI::IsMember({"fast", "reference"}));
  c->add_option("--format", o->format, "Output format")->check(CLI::IsMember({"table", "json"}));
  c->callback([o, &result] { result = run_probe(*o); });
}

}  // namespace canyon::cli
