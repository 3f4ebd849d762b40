// canyon probe: one receiver point, every satellite: line of sight, blocking building, the
// shortest wall reflection, and the receiver's fix there (the probe stage, pipeline/probe).
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "canyon/city/snap.hpp"
#include "canyon/core/error.hpp"
#include "city_options.hpp"
#include "cli_support.hpp"
#include "command_runner.hpp"
#include "commands.hpp"
#include "point_integrity.hpp"
#include "point_probe.hpp"
#include "receiver_options.hpp"

namespace canyon::cli {
namespace {

using Json = nlohmann::ordered_json;

struct ProbeFlags {
  std::vector<std::string> buildings;
  CityLoadFlags load;
  std::vector<std::string> nav;
  double extrapolate_h = 0;
  std::string time, at, engine = "fast", format = "table", contact_method = "exact";
  bool agl = false;
  std::optional<double> ground_height_m;
  double snap_m = 3;
  ReceiverFlags receiver;
  std::string error_model;
  receiver::IntegrityBudget budget;
};

Json or_null(const std::optional<std::string>& s) {
  return s ? Json(*s) : Json(nullptr);
}

Json satellite_json(const probe::ProbeSatellite& s) {
  Json j;
  j["sat"] = s.sat;
  j["az_deg"] = s.az_deg;
  j["el_deg"] = s.el_deg;
  j["class"] = raytrace::to_string(s.cls);
  j["direct_blocked_by"] = or_null(s.blocked_by);
  if (s.reflection) {
    const auto& r = *s.reflection;
    j["reflection"] = {
        {"building", r.building},
        {"edge", r.edge},
        {"point",
         {{"lat", r.point.lat_deg()}, {"lon", r.point.lon_deg()}, {"h", r.point.height_m}}},
        {"extra_path_m", r.extra_path_m}};
    // A double reflection (receiver.double_reflection): its order and the wall the signal met
    // first (a single bounce's keys stay as they were).
    if (r.far) {
      j["reflection"]["order"] = 2;
      j["reflection"]["first_bounce"] = {{"building", r.far->building},
                                         {"edge", r.far->edge},
                                         {"point",
                                          {{"lat", r.far->point.lat_deg()},
                                           {"lon", r.far->point.lon_deg()},
                                           {"h", r.far->point.height_m}}}};
    }
  } else {
    j["reflection"] = nullptr;
  }
  // A blocked satellite whose signal is tracked over the roof edges (receiver.diffraction) has an
  // error and a C/N0 like any other.
  const bool diffracted = std::isfinite(s.outcome.diffraction_loss_db);
  const bool blocked = s.cls == raytrace::SignalClass::BLOCKED && !diffracted;
  if (s.diffraction) {
    j["diffraction"] = {{"edges", s.diffraction->edges()},
                        {"excess_path_m", s.diffraction->excess_m},
                        {"tracked", diffracted}};
    if (diffracted) j["diffraction"]["loss_db"] = s.outcome.diffraction_loss_db;
  } else {
    j["diffraction"] = nullptr;
  }
  j["pseudorange_error_m"] = blocked ? Json(nullptr) : Json(s.outcome.error_m);
  j["used"] = s.outcome.used;
  j["weight"] = s.outcome.weight;
  if (!s.outcome.used && !blocked) j["not_used_because"] = s.outcome.reason;
  // The tracked signal and its modelled C/N0 (the reflection's for NLOS), and how much weaker
  // than the direct signal the reflection arrives.
  j["signal"] = receiver::to_string(s.outcome.signal);
  j["cn0_dbhz"] = blocked ? Json(nullptr) : Json(s.outcome.cn0_dbhz);
  if (s.reflection && std::isfinite(s.outcome.reflection_loss_db))
    j["reflection"]["loss_db"] = s.outcome.reflection_loss_db;
  return j;
}

Json fix_json(const probe::ProbeResult& r, const receiver::ReceiverSettings& rx,
              const std::string& profile) {
  const predict::CellPrediction& p = r.prediction;
  Json fj;
  fj["status"] = p.fix ? "ok" : "no_fix";
  if (p.fix) {
    fj["lat"] = r.fix_position->lat_deg();
    fj["lon"] = r.fix_position->lon_deg();
    fj["h"] = r.fix_position->height_m;
    fj["error_h_m"] = p.fix_error_h_m;
    fj["error_3d_m"] = r.error_3d_m;
    fj["hdop"] = p.hdop;
    fj["pdop"] = p.pdop;
    // What the map stores: the fix error and the profile's open-sky floor, root-sum-square.
    fj["error_h_with_floor_m"] = p.error_h_m;
    fj["contact_points"] = *r.contact_points;
  } else {
    for (const char* k : {"lat", "lon", "h", "error_h_m", "error_3d_m", "hdop", "pdop"})
      fj[k] = nullptr;
    fj["reason"] = p.reason;
  }
  fj["n_used"] = p.n_used;
  fj["clock_mode"] = receiver::to_string(rx.clock_mode);
  fj["receiver_profile"] = profile.empty() ? Json(nullptr) : Json(profile);
  fj["signals"] = receiver::to_string(rx.signals);
  fj["error_floor_m"] = rx.error_floor_m;
  if (rx.signals == receiver::SignalTreatment::Raim) {
    fj["raim_excluded"] = p.raim_excluded;
    fj["raim_alarm"] = p.raim_alarm;
  }
  return fj;
}

void print_table(const probe::ProbeResult& r, const Json& sats,
                 const receiver::ReceiverSettings& rx) {
  std::printf(
      "receiver %.7f, %.7f, h %.2f m (%.2f m above ground), %s, engine %s, "
      "sky view factor %.3f\n",
      r.receiver.lat_deg(), r.receiver.lon_deg(), r.receiver.height_m, r.h_agl, r.time_utc.c_str(),
      r.engine.c_str(), r.sky_view_factor);
  std::printf("%-4s %7s %6s %-9s %-22s %-22s %5s %12s %10s %4s\n", "sat", "az_deg", "el_deg",
              "class", "blocked_by", "reflector", "edge", "extra_m", "pr_err_m", "used");
  const auto text = [](const Json& v) {
    return v.is_null() ? std::string("-") : v.is_string() ? v.get<std::string>() : v.dump();
  };
  for (const auto& j : sats) {
    const bool refl = !j["reflection"].is_null();
    char extra[32] = "-", error[32] = "-";
    if (refl)
      std::snprintf(extra, sizeof extra, "%.3f", j["reflection"]["extra_path_m"].get<double>());
    if (!j["pseudorange_error_m"].is_null())
      std::snprintf(error, sizeof error, "%.3f", j["pseudorange_error_m"].get<double>());
    std::printf("%-4s %7.2f %6.2f %-9s %-22s %-22s %5s %12s %10s %4s\n",
                j["sat"].get<std::string>().c_str(), j["az_deg"].get<double>(),
                j["el_deg"].get<double>(), j["class"].get<std::string>().c_str(),
                text(j["direct_blocked_by"]).c_str(),
                refl ? text(j["reflection"]["building"]).c_str() : "-",
                refl ? text(j["reflection"]["edge"]).c_str() : "-", extra, error,
                j["used"].get<bool>() ? "yes" : "no");
  }
  const predict::CellPrediction& p = r.prediction;
  if (p.fix) {
    std::printf(
        "fix: ok, %d satellites (clock %s): horizontal error %.2f m, 3D %.2f m, "
        "HDOP %.2f, PDOP %.2f\n",
        p.n_used, receiver::to_string(rx.clock_mode), p.fix_error_h_m, r.error_3d_m, p.hdop,
        p.pdop);
  } else {
    std::printf("fix: no_fix (%s)\n", p.reason.c_str());
  }
}

int run_probe(const ProbeFlags& f) {
  probe::ProbeRequest q;
  as_usage("", [&] {
    q.time = geo::parse_iso8601(f.time);
    q.at = parse_lat_lon_height(f.at);
    q.receiver = f.receiver.resolve();
    q.contact_method = city::contact_method_from_string(f.contact_method);
  });
  // The error model before any work: a bad file fails at once.
  std::optional<receiver::ErrorModel> model;
  if (!f.error_model.empty()) model = receiver::ErrorModel::read(f.error_model);
  q.buildings = f.buildings;
  q.load = f.load.to_options();
  q.navigation = f.nav;
  q.extrapolate_h = f.extrapolate_h;
  q.agl = f.agl;
  q.ground_height_m = f.ground_height_m;
  q.snap_m = f.snap_m;
  q.reference_engine = f.engine == "reference";
  const probe::ProbeResult r = [&] {
    try {
      return probe::probe_point(q);
    } catch (const probe::InsideBuilding& e) {  // said with the point as the user gave it
      throw std::runtime_error("the receiver (" + f.at + ") is " + e.what());
    }
  }();
  if (r.snapped_m > 0) {
    std::fprintf(stderr,
                 "canyon probe: warning: the receiver (%s) was %.2f m inside building %s: moved "
                 "%.2f m out (%.2f m beyond its wall)\n",
                 f.at.c_str(), r.snapped_m - city::kSnapClearanceM, r.snapped_from.c_str(),
                 r.snapped_m, city::kSnapClearanceM);
  }
  Json sats = Json::array();
  for (const auto& s : r.satellites) sats.push_back(satellite_json(s));
  // The predicted protection level of the model's fix (--error-model).
  std::optional<receiver::ProtectionLevel> pl;
  if (model) pl = probe::predicted_protection_level(r, *model, f.budget);
  if (f.format == "json") {
    Json out;
    out["receiver"] = {{"lat", r.receiver.lat_deg()},
                       {"lon", r.receiver.lon_deg()},
                       {"h", r.receiver.height_m},
                       {"h_agl", r.h_agl},
                       // The ground under it: elevation in the city model's vertical reference
                       // and its ellipsoidal height (h - h_agl).
                       {"ground_elevation_m", r.ground_m},
                       {"ground_h", r.receiver.height_m - r.h_agl},
                       // Moved out of a footprint by this much (0: not moved), and whose.
                       {"snapped_m", r.snapped_m},
                       {"snapped_from", r.snapped_m > 0 ? Json(r.snapped_from) : Json(nullptr)},
                       {"x", r.x},
                       {"y", r.y},
                       {"crs", r.crs},
                       // The share of the sky (cosine-weighted) the model leaves open.
                       {"sky_view_factor", r.sky_view_factor},
                       {"time_utc", r.time_utc},
                       {"engine", r.engine}};
    out["satellites"] = sats;
    out["fix"] = fix_json(r, q.receiver, f.receiver.profile);
    if (pl)
      out["integrity"] = {{"available", pl->available},
                          {"hpl_m", pl->available ? Json(pl->hpl_m) : Json()},
                          {"hpl_ff_m", pl->available ? Json(pl->hpl_ff_m) : Json()},
                          {"fault_modes", pl->modes},
                          {"p_not_monitored", pl->p_not_monitored},
                          {"reason", pl->reason},
                          {"error_model", f.error_model}};
    std::cout << out.dump(2) << '\n';
  } else {
    print_table(r, sats, q.receiver);
    if (pl && pl->available)
      std::printf("integrity: HPL %.2f m (fault-free %.2f m), %d fault modes monitored\n",
                  pl->hpl_m, pl->hpl_ff_m, pl->modes);
    else if (pl)
      std::printf("integrity: unavailable (%s)\n", pl->reason.c_str());
  }
  return kExitOk;
}

}  // namespace

void register_probe(CLI::App& app, int& result) {
  auto f = std::make_shared<ProbeFlags>();
  CLI::App* c = app.add_subcommand(
      "probe", "One receiver point, all satellites: LOS/MULTIPATH/NLOS/BLOCKED and reflections");
  c->add_option("--buildings", f->buildings, "Building source(s) (any OGR format)")->required();
  add_city_load_flags(*c, f->load);
  c->add_option("--nav", f->nav, "Navigation file(s): RINEX nav, YUMA, SEM")->required();
  c->add_option("--extrapolate-h", f->extrapolate_h,
                "Propagate broadcast records up to this many hours past their validity "
                "(GLONASS at most 4 h, SBAS never); 0 = off")
      ->check(finite_number() & CLI::Range(0.0, 168.0));
  c->add_option("--time", f->time, "Instant, ISO 8601 with a scale (…Z, +hh:mm, ' GPST')")
      ->required();
  c->add_option("--at", f->at,
                "Receiver LAT,LON,H (H above the ellipsoid, or with --agl above ground)")
      ->required();
  c->add_flag("--agl", f->agl, "H in --at is metres above the local ground");
  c->add_option("--ground-height", f->ground_height_m,
                "Ellipsoidal height of the model's ground datum [m] for sources whose heights "
                "are above the ground (default 0); sources with elevations use the geoid")
      ->check(finite_number());
  c->add_option("--snap-m", f->snap_m,
                "A point at most this far inside a footprint is moved out (0.25 m beyond the "
                "wall, with a warning); 0 = refuse it")
      ->check(finite_number() & CLI::Range(0.0, 100.0));
  add_receiver_flags(*c, f->receiver, false, true);
  c->add_option("--error-model", f->error_model,
                "An error model (canyon errormodel fit): print the predicted horizontal "
                "protection level of the fix");
  add_integrity_budget_flags(*c, f->budget);
  c->add_option("--contact-method", f->contact_method,
                "Contact points at the fix's error radius: exact (walls) or corners (the paper's)")
      ->check(CLI::IsMember({"exact", "corners"}));
  c->add_option("--engine", f->engine, "Ray-tracing engine")
      ->check(CLI::IsMember({"fast", "reference"}));
  c->add_option("--format", f->format, "Output format")->check(CLI::IsMember({"table", "json"}));
  c->footer(
      "Exit status: 0 done, 1 bad input (a file, or a point inside a building), 2 bad usage.");
  on_run(c, "canyon probe", result, [f] { return run_probe(*f); });
}

}  // namespace canyon::cli
