// canyon sky: the satellites at a time, seen from a place.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "canyon/core/error.hpp"
#include "canyon/gnss/nav_file.hpp"
#include "canyon/gnss/sky.hpp"
#include "cli_support.hpp"
#include "command_runner.hpp"
#include "commands.hpp"

namespace canyon::cli {
namespace {

struct SkyOptions {
  std::vector<std::string> nav_files;
  std::string time;
  std::string at;
  double mask_deg = 0.0;
  double extrapolate_h = 0.0;
  std::string format = "table";
};

std::string fixed(double v, int decimals) {
  char out[64];
  std::snprintf(out, sizeof out, "%.*f", decimals, v);
  return out;
}

std::string sci(double v) {
  if (std::isnan(v)) return "";  // an SP3 sample without a clock, and no broadcast record
  char out[64];
  std::snprintf(out, sizeof out, "%.12e", v);
  return out;
}

struct Row {
  std::string sat, source, x, y, z, clock, az, el, age_h;
};

Row to_row(const gnss::SkySatellite& s) {
  Row r{s.sat.to_string(),
        std::string(gnss::to_string(s.source)),
        fixed(s.state.position.x(), 3),
        fixed(s.state.position.y(), 3),
        fixed(s.state.position.z(), 3),
        sci(s.state.clock_s),
        "",
        "",
        fixed(s.age_s / 3600.0, 3)};
  if (s.look) {
    r.az = fixed(s.look->azimuth_rad * geo::kRadToDeg, 4);
    r.el = fixed(s.look->elevation_rad * geo::kRadToDeg, 4);
  }
  return r;
}

void write_csv(const gnss::Sky& sky) {
  std::cout << "sat,source,x_m,y_m,z_m,clock_s,az_deg,el_deg,age_h\n";
  for (const auto& s : sky.satellites) {
    const Row r = to_row(s);
    std::cout << r.sat << ',' << r.source << ',' << r.x << ',' << r.y << ',' << r.z << ','
              << r.clock << ',' << r.az << ',' << r.el << ',' << r.age_h << '\n';
  }
}

void write_table(const gnss::Sky& sky, const gnss::SkyQuery& q) {
  std::printf("%s (%s)\n", geo::format_iso8601(q.time, geo::TimeScale::UTC).c_str(),
              geo::format_iso8601(q.time, geo::TimeScale::GPST).c_str());
  std::printf("%-4s %-12s %15s %15s %15s %19s %9s %8s %8s\n", "sat", "source", "x_m", "y_m", "z_m",
              "clock_s", "az_deg", "el_deg", "age_h");
  for (const auto& s : sky.satellites) {
    const Row r = to_row(s);
    std::printf("%-4s %-12s %15s %15s %15s %19s %9s %8s %8s\n", r.sat.c_str(), r.source.c_str(),
                r.x.c_str(), r.y.c_str(), r.z.c_str(), r.clock.c_str(), r.az.c_str(), r.el.c_str(),
                r.age_h.c_str());
  }
  std::printf("%zu satellite(s)\n", sky.satellites.size());
}

void write_json(const gnss::Sky& sky, const gnss::SkyQuery& q, const gnss::NavigationSet& nav) {
  nlohmann::ordered_json out;
  out["time_utc"] = geo::format_iso8601(q.time, geo::TimeScale::UTC);
  out["time_gpst"] = geo::format_iso8601(q.time, geo::TimeScale::GPST);
  if (q.observer) {
    out["observer"] = {{"lat_deg", q.observer->lat_deg()},
                       {"lon_deg", q.observer->lon_deg()},
                       {"height_m", q.observer->height_m}};
    out["mask_deg"] = q.mask_deg;
  } else {
    out["observer"] = nullptr;
  }
  out["extrapolate_h"] = nav.extrapolation_hours();
  auto& sats = out["satellites"] = nlohmann::ordered_json::array();
  for (const auto& s : sky.satellites) {
    nlohmann::ordered_json j;
    j["sat"] = s.sat.to_string();
    j["source"] = gnss::to_string(s.source);
    j["x_m"] = s.state.position.x();
    j["y_m"] = s.state.position.y();
    j["z_m"] = s.state.position.z();
    j["clock_s"] = s.state.clock_s;
    j["age_h"] = s.age_s / 3600.0;
    if (s.look) {
      j["az_deg"] = s.look->azimuth_rad * geo::kRadToDeg;
      j["el_deg"] = s.look->elevation_rad * geo::kRadToDeg;
    } else {
      j["az_deg"] = nullptr;
      j["el_deg"] = nullptr;
    }
    sats.push_back(j);
  }
  auto& none = out["unavailable"] = nlohmann::ordered_json::array();
  for (const auto& [sat, reason] : sky.unavailable) {
    none.push_back({{"sat", sat.to_string()}, {"reason", reason}});
  }
  auto& screened = out["screened"] = nlohmann::ordered_json::array();
  for (const auto& s : nav.screened()) {
    screened.push_back({{"sat", s.sat.to_string()},
                        {"epoch_gpst", geo::format_iso8601(s.epoch, geo::TimeScale::GPST)},
                        {"file", s.file},
                        {"line", s.line},
                        {"reason", s.reason}});
  }
  std::cout << out.dump(2) << '\n';
}

int run_sky(const SkyOptions& o) {
  gnss::SkyQuery query;
  as_usage("", [&] {
    query.time = geo::parse_iso8601(o.time);
    if (!o.at.empty()) query.observer = parse_lat_lon_height(o.at);
  });
  query.mask_deg = o.mask_deg;

  const gnss::NavigationSet nav = gnss::load_navigation(o.nav_files, query.time, o.extrapolate_h);
  for (const auto& note : nav.notes()) std::cerr << "canyon sky: note: " << note << '\n';
  for (const auto& s : nav.screened()) {
    std::cerr << "canyon sky: warning: " << s.file << ':' << s.line << ": " << s.sat.to_string()
              << " record at " << geo::format_iso8601(s.epoch, geo::TimeScale::GPST)
              << " screened out: " << s.reason << '\n';
  }

  const gnss::Sky sky = gnss::compute_sky(nav, query);
  if (o.format == "csv") {
    write_csv(sky);
  } else if (o.format == "json") {
    write_json(sky, query, nav);
  } else {
    write_table(sky, query);
  }
  if (!sky.unavailable.empty()) {
    std::cerr << "canyon sky: no usable orbit at " << geo::format_iso8601(query.time) << " for "
              << sky.unavailable.size() << " satellite(s):";
    for (const auto& [sat, reason] : sky.unavailable) {
      std::cerr << "\n  " << sat.to_string() << ": " << reason;
    }
    std::cerr << '\n';
  }
  return kExitOk;
}

}  // namespace

void register_sky(CLI::App& app, int& result) {
  auto options = std::make_shared<SkyOptions>();
  CLI::App* sky = app.add_subcommand(
      "sky",
      "Satellite positions and clocks at a time (from RINEX nav, YUMA or SEM files), and their "
      "azimuth/elevation from a place");
  sky->add_option("--nav", options->nav_files,
                  "Navigation file: RINEX 2/3/4 nav (gzip ok), YUMA or SEM almanac, SP3 precise "
                  "or predicted orbits; repeatable. The format is detected from the content")
      ->required();
  sky->add_option("--time", options->time,
                  "Instant, ISO 8601 with a scale: 2026-04-27T12:00:00Z (UTC), "
                  "'2026-04-27T12:00:00 GPST', or an offset like +08:00")
      ->required();
  sky->add_option("--at", options->at,
                  "Observer LAT,LON[,H]: degrees, metres above the WGS 84 ellipsoid");
  sky->add_option("--mask", options->mask_deg,
                  "Elevation mask in degrees (with --at): only satellites at or above it")
      ->check(finite_number() & CLI::Range(-90.0, 90.0));
  sky->add_option("--extrapolate-h", options->extrapolate_h,
                  "Propagate broadcast records up to this many hours past their validity "
                  "(source 'extrapolated'; GLONASS at most 4 h, SBAS never); 0 = off")
      ->check(finite_number() & CLI::Range(0.0, 168.0));
  sky->add_option("--format", options->format, "Output format")
      ->check(CLI::IsMember({"table", "csv", "json"}));
  on_run(sky, "canyon sky", result, [options] { return run_sky(*options); });
}

}  // namespace canyon::cli
