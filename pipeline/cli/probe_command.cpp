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
#include "canyon/receiver/position_fix.hpp"
#include "canyon/receiver/raim.hpp"
#include "canyon/receiver/receiver_profile.hpp"
#include "city_options.hpp"
#include "cli_support.hpp"
#include "commands.hpp"
#include "receiver_options.hpp"

namespace canyon::cli {
namespace {

struct ProbeOptions {
  std::vector<std::string> buildings;
  CityLoadFlags load;
  std::vector<std::string> nav;
  std::string time, at, engine = "fast", format = "table";
  bool agl = false;
  double ground_height_m = 0.0;
  double mask_deg = 10.0;
  ReceiverFlags receiver;
  std::string clock_mode = "estimated";
  bool elevation_weights = false;
  bool exclude_nlos = false;
  // --receiver-profile: signal treatment and open-sky floor (the correlator, spacing,
  // attenuation, bandwidth and mask come from it unless given as flags).
  std::string profile;
  receiver::SignalTreatment signals = receiver::SignalTreatment::UseAll;
  receiver::Cn0Model cn0;
  receiver::RaimOptions raim;
  double error_floor_m = 0;
};

receiver::PathClass path_class(raytrace::SignalClass c) {
  switch (c) {
    case raytrace::SignalClass::LOS:
      return receiver::PathClass::LOS;
    case raytrace::SignalClass::MULTIPATH:
      return receiver::PathClass::MULTIPATH;
    case raytrace::SignalClass::NLOS:
      return receiver::PathClass::NLOS;
    case raytrace::SignalClass::BLOCKED:
      return receiver::PathClass::BLOCKED;
  }
  return receiver::PathClass::BLOCKED;
}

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
  q.mask_deg = 0.0;  // list everything above the horizon; the receiver mask decides "used"
  const gnss::Sky sky = gnss::compute_sky(nav, q);
  const receiver::MultipathEnvelope envelope(o.receiver.to_config());
  receiver::PseudorangeOptions pr_options;
  pr_options.mask_deg = o.mask_deg;
  pr_options.elevation_weights = o.elevation_weights;
  pr_options.exclude_nlos = o.exclude_nlos;
  std::vector<receiver::SignalObservation> observations;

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
  // Built separately and attached last: ordered_json keeps keys in a vector, so a reference
  // into `out` would dangle once "fix" is added.
  nlohmann::ordered_json sats = nlohmann::ordered_json::array();
  bool inside = false;
  std::vector<raytrace::TraceResult> traces;
  for (const auto& s : sky.satellites) {
    traces.push_back(engine->trace(receiver, frame.from_ecef(*s.apparent_position)));
    if (traces.back().receiver_inside) {
      inside = true;
      break;
    }
    const auto& r = traces.back();
    observations.push_back({*s.apparent_position, static_cast<int>(static_cast<char>(s.sat.system)),
                            path_class(r.cls), r.reflection ? r.reflection->extra_path_m : 0.0,
                            s.look->elevation_rad});
  }
  if (inside) {
    std::cerr << "canyon probe: error: the receiver (" << o.at
              << ") is inside a building at that height\n";
    return kExitBadInput;
  }
  auto simulated = receiver::simulate_pseudoranges(observations, envelope, pr_options);
  const geo::Ecef truth = geo::to_ecef(receiver_geo);
  // The profile's signal treatment, as the map stage applies it.
  std::vector<double> cn0(observations.size(), NAN);
  if (o.signals == receiver::SignalTreatment::Cn0Mask) {
    for (std::size_t k = 0; k < observations.size(); ++k) {
      const auto& ob = observations[k];
      cn0[k] =
          receiver::signal_cn0_dbhz(o.cn0, ob.elevation_rad, (ob.satellite - truth).norm(),
                                    ob.cls == receiver::PathClass::NLOS, o.receiver.attenuation_db);
      if (simulated[k].used && cn0[k] < o.cn0.mask_dbhz) {
        simulated[k].used = false;
        simulated[k].weight = 0;
        simulated[k].reason = "below C/N0 mask";
      }
    }
  }
  int raim_excluded = 0;
  bool raim_alarm = false;
  if (o.signals == receiver::SignalTreatment::Raim && !observations.empty()) {
    std::vector<Eigen::Vector3d> los;
    std::vector<int> systems;
    std::vector<std::uint8_t> used;
    std::vector<double> weight, error;
    for (std::size_t k = 0; k < observations.size(); ++k) {
      const auto& look = *sky.satellites[k].look;
      const double ce = std::cos(look.elevation_rad);
      los.emplace_back(ce * std::sin(look.azimuth_rad), ce * std::cos(look.azimuth_rad),
                       std::sin(look.elevation_rad));
      systems.push_back(observations[k].system);
      used.push_back(simulated[k].used ? 1 : 0);
      weight.push_back(simulated[k].used ? simulated[k].weight : 0.0);
      error.push_back(simulated[k].error_m);
    }
    const receiver::LinearFixer fixer(los, systems,
                                      o.clock_mode == "synchronized"
                                          ? receiver::ClockMode::Synchronized
                                          : receiver::ClockMode::Estimated);
    const auto r = receiver::raim_fix(fixer, used.data(), weight.data(), error.data(), o.raim);
    raim_excluded = r.excluded;
    raim_alarm = r.alarm;
    for (std::size_t k = 0; k < observations.size(); ++k) {
      if (simulated[k].used && !used[k]) {
        simulated[k].used = false;
        simulated[k].weight = 0;
        simulated[k].reason = "excluded by RAIM";
      }
    }
  }
  for (std::size_t k = 0; k < sky.satellites.size(); ++k) {
    const auto& s = sky.satellites[k];
    const auto& r = traces[k];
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
    const auto& p = simulated[k];
    j["pseudorange_error_m"] = r.cls == raytrace::SignalClass::BLOCKED
                                   ? nlohmann::ordered_json(nullptr)
                                   : nlohmann::ordered_json(p.error_m);
    j["used"] = p.used;
    j["weight"] = p.weight;
    if (!p.used && r.cls != raytrace::SignalClass::BLOCKED) j["not_used_because"] = p.reason;
    if (o.signals == receiver::SignalTreatment::Cn0Mask && k < cn0.size()) j["cn0_dbhz"] = cn0[k];
    sats.push_back(j);
  }
  receiver::FixOptions fix_options;
  fix_options.clock = o.clock_mode == "synchronized" ? receiver::ClockMode::Synchronized
                                                     : receiver::ClockMode::Estimated;
  const receiver::Fix fix =
      receiver::solve_fix(truth, receiver::used_measurements(observations, simulated), fix_options);
  nlohmann::ordered_json fj;
  fj["status"] = fix.ok ? "ok" : "no_fix";
  if (fix.ok) {
    const geo::Geodetic g = geo::to_geodetic(fix.position);
    fj["lat"] = g.lat_deg();
    fj["lon"] = g.lon_deg();
    fj["h"] = g.height_m;
    fj["error_h_m"] = fix.error_h_m;
    fj["error_3d_m"] = fix.error_3d_m;
    fj["hdop"] = fix.hdop;
    fj["pdop"] = fix.pdop;
    // What the map stores: the fix error and the profile's open-sky floor, root-sum-square.
    fj["error_h_with_floor_m"] = receiver::with_error_floor(fix.error_h_m, o.error_floor_m);
  } else {
    for (const char* k : {"lat", "lon", "h", "error_h_m", "error_3d_m", "hdop", "pdop"})
      fj[k] = nullptr;
    fj["reason"] = fix.reason;
  }
  fj["n_used"] = fix.n_used;
  fj["clock_mode"] = receiver::to_string(fix_options.clock);
  fj["receiver_profile"] =
      o.profile.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(o.profile);
  fj["signals"] = receiver::to_string(o.signals);
  fj["error_floor_m"] = o.error_floor_m;
  if (o.signals == receiver::SignalTreatment::Raim) {
    fj["raim_excluded"] = raim_excluded;
    fj["raim_alarm"] = raim_alarm;
  }
  out["satellites"] = sats;
  out["fix"] = fj;
  if (o.format == "json") {
    std::cout << out.dump(2) << '\n';
    return kExitOk;
  }
  std::printf("receiver %.7f, %.7f, h %.2f m (%.2f m above ground), %s, engine %s\n",
              receiver_geo.lat_deg(), receiver_geo.lon_deg(), receiver_geo.height_m,
              z - model.ground_elevation_m, geo::format_iso8601(t).c_str(), engine->name());
  std::printf("%-4s %7s %6s %-9s %-22s %-22s %5s %12s %10s %4s\n", "sat", "az_deg", "el_deg",
              "class", "blocked_by", "reflector", "edge", "extra_m", "pr_err_m", "used");
  for (const auto& j : sats) {
    const bool refl = !j["reflection"].is_null();
    const auto text = [](const nlohmann::ordered_json& v) {
      return v.is_null() ? std::string("-") : v.is_string() ? v.get<std::string>() : v.dump();
    };
    char extra[32] = "-", error[32] = "-";
    if (refl)
      std::snprintf(extra, sizeof extra, "%.3f", j["reflection"]["extra_path_m"].get<double>());
    if (!j["pseudorange_error_m"].is_null()) {
      std::snprintf(error, sizeof error, "%.3f", j["pseudorange_error_m"].get<double>());
    }
    std::printf("%-4s %7.2f %6.2f %-9s %-22s %-22s %5s %12s %10s %4s\n",
                j["sat"].get<std::string>().c_str(), j["az_deg"].get<double>(),
                j["el_deg"].get<double>(), j["class"].get<std::string>().c_str(),
                text(j["direct_blocked_by"]).c_str(),
                refl ? text(j["reflection"]["building"]).c_str() : "-",
                refl ? text(j["reflection"]["edge"]).c_str() : "-", extra, error,
                j["used"].get<bool>() ? "yes" : "no");
  }
  if (fix.ok) {
    std::printf(
        "fix: ok, %d satellites (clock %s): horizontal error %.2f m, 3D %.2f m, "
        "HDOP %.2f, PDOP %.2f\n",
        fix.n_used, receiver::to_string(fix_options.clock), fix.error_h_m, fix.error_3d_m, fix.hdop,
        fix.pdop);
  } else {
    std::printf("fix: no_fix (%s)\n", fix.reason.c_str());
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
  c->add_option("--mask", o->mask_deg,
                "Receiver elevation mask [deg]: lower satellites are listed, not used")
      ->check(CLI::Range(-90.0, 90.0));
  add_receiver_flags(*c, o->receiver);
  c->add_option(
       "--clock-mode", o->clock_mode,
       "estimated (clock + inter-system biases) or synchronized (position only, as the paper)")
      ->check(CLI::IsMember({"estimated", "synchronized"}));
  c->add_flag("--elevation-weights", o->elevation_weights,
              "Weight pseudoranges by sin^2(elevation)");
  c->add_flag(
      "--exclude-nlos", o->exclude_nlos,
      "Do not use NLOS signals (as a receiver with a C/N0 mask rejecting weak reflections)");
  c->add_option("--receiver-profile", o->profile,
                "Named receiver profile (paper, ublox-m8t, smartphone; datasets/"
                "receiver_profiles.toml): correlator, front end, mask, open-sky error floor and "
                "signal treatment; explicit flags override it");
  c->add_option("--engine", o->engine, "Ray-tracing engine")
      ->check(CLI::IsMember({"fast", "reference"}));
  c->add_option("--format", o->format, "Output format")->check(CLI::IsMember({"table", "json"}));
  c->callback([o, c, &result] {
    if (!o->profile.empty()) {
      try {
        const auto& p = receiver::find_profile(receiver::builtin_profiles(), o->profile);
        if (!c->count("--correlator"))
          o->receiver.correlator = receiver::to_string(p.correlator.correlator);
        if (!c->count("--spacing")) o->receiver.spacing_chips = p.correlator.spacing_chips;
        if (!c->count("--attenuation-db")) o->receiver.attenuation_db = p.correlator.attenuation_db;
        if (!c->count("--bandwidth-mhz")) o->receiver.bandwidth_mhz = p.correlator.bandwidth_mhz;
        if (!c->count("--mask")) o->mask_deg = p.mask_deg;
        o->signals = p.signals;
        o->cn0 = p.cn0;
        o->raim = p.raim;
        o->error_floor_m = p.error_floor_m;
      } catch (const std::invalid_argument& e) {
        std::cerr << "canyon probe: error: " << e.what() << '\n';
        result = kExitUsage;
        return;
      }
    }
    result = run_probe(*o);
  });
}

}  // namespace canyon::cli
