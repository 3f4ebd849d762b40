// Issue 24, part 4: how far extrapolated broadcast orbits are off, and what that does to a map.
//
// 1. Orbit error growth: the shared 2010-07-01 GPS file's records before 06:00 GPST, propagated
//    to every 15-min epoch of 06:00-24:00 (NavigationSet extrapolation), against that day's IGS
//    final orbit (igs15904.sp3); per hour of age the median, p95 and max 3D difference. Baseline
//    in the same run: the whole file's records within their validity against the same SP3.
// 2. Effect on a map layer: the Manhattan model at 1 m, receivers 2 m above the ground datum,
//    every satellite above 10 deg at 2026-04-27T23:30 GPST, traced with the fast engine for the
//    orbits of the whole BRDM file (within validity: the truth here, ~1 m off) and for those
//    extrapolated from its records before 11:30 (+12 h) and before 00:30 (+23 to +23.5 h); the
//    fraction of (cell, satellite) pairs whose class or reflecting wall differs, and the change
//    of the extra path where both reflect off the same wall.
// Run: build/release/canyon_forecast_study   (figures in docs/forecast.md)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "canyon/city/city_model.hpp"
#include "canyon/gnss/nav_file.hpp"
#include "canyon/gnss/rinex_nav.hpp"
#include "canyon/gnss/sky.hpp"
#include "canyon/gnss/sp3.hpp"
#include "canyon/raytrace/engine.hpp"
#include "canyon/raytrace/scene_frame.hpp"
#include "manhattan_layer.hpp"

using namespace canyon;

namespace {

const std::string kData = CANYON_SHARED_DATASETS;

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

// The records of `path` whose reference epoch is before `cutoff`, extrapolation on.
gnss::NavigationSet records_before(const std::string& path, geo::GpsTime cutoff,
                                   double extrapolate_h) {
  gnss::RinexNavFile f = gnss::read_rinex_nav(path);
  std::vector<gnss::Ephemeris> kept;
  for (auto& r : f.records)
    if (gnss::reference_epoch(r) < cutoff) kept.push_back(std::move(r));
  gnss::NavigationSet nav;
  nav.set_extrapolation_hours(extrapolate_h);
  nav.add(std::move(kept), path);
  nav.finalize();
  return nav;
}

void orbit_growth() {
  const std::string nav_path = kData + "/gnss/brdc1820.10n";
  const gnss::Sp3File sp3 = gnss::read_sp3(kData + "/gnss/igs15904.sp3");
  const geo::GpsTime day = sp3.epochs.front();
  const geo::GpsTime cutoff = day + 6 * 3600.0;
  const gnss::NavigationSet forecast = records_before(nav_path, cutoff, 24.0);
  gnss::NavigationSet truth;
  gnss::load_nav_file(truth, nav_path, day);
  truth.finalize();
  std::map<int, std::vector<double>> by_hour, baseline;
  std::map<int, std::vector<double>> age_by_hour;
  for (const auto& [sat, samples] : sp3.samples) {
    for (const auto& s : samples) {
      if (s.time < cutoff) continue;
      const int hour = static_cast<int>((s.time - day) / 3600.0);
      if (const auto chosen = forecast.select(sat, s.time)) {
        const auto state = gnss::evaluate(*chosen->record, s.time);
        by_hour[hour].push_back((state.position - s.position).norm());
        age_by_hour[hour].push_back(chosen->age_s / 3600.0);
      }
      if (const auto state = truth.state(sat, s.time))
        baseline[hour].push_back((state->position - s.position).norm());
    }
  }
  std::printf(
      "## Orbit error growth: GPS records before 06:00 GPST of 2010-07-01 vs IGS final\n\n");
  std::printf(
      "| hour (GPST) | samples | median age (h) | median (m) | p95 (m) | max (m) | baseline "
      "median / p95 (m) |\n|---|---|---|---|---|---|---|\n");
  for (const auto& [hour, d] : by_hour) {
    const auto& b = baseline[hour];
    std::printf("| %02d-%02d | %zu | %.1f | %.0f | %.0f | %.0f | %.2f / %.2f |\n", hour, hour + 1,
                d.size(), quantile(age_by_hour[hour], 0.5), quantile(d, 0.5), quantile(d, 0.95),
                quantile(d, 1.0), quantile(b, 0.5), quantile(b, 0.95));
  }
  std::printf("\n");
}

// The satellites above 10 deg at t, by id, in the scene frame; counts the extrapolated ones.
std::map<std::string, raytrace::Vec3> sky(const gnss::NavigationSet& nav,
                                          const bench::ManhattanLayer& l, geo::GpsTime t,
                                          int* extrapolated = nullptr) {
  const bench::SceneSky sky = bench::scene_sky(nav, *l.frame, t, 10);
  std::map<std::string, raytrace::Vec3> out;
  for (std::size_t s = 0; s < sky.ids.size(); ++s) {
    out[sky.ids[s]] = sky.positions[s];
    if (extrapolated && sky.sources[s] == gnss::OrbitSource::Extrapolated) ++*extrapolated;
  }
  return out;
}

void map_effect() {
  const bench::ManhattanLayer l(kData, 1.0, 2.0);
  const std::string path = kData + "/gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz";
  const geo::GpsTime t = geo::parse_iso8601("2026-04-27T23:30:00 GPST");
  gnss::NavigationSet truth_nav;
  gnss::load_nav_file(truth_nav, path, t);
  truth_nav.finalize();
  const auto truth = sky(truth_nav, l, t);
  const auto engine = raytrace::make_fast_engine(*l.scene);

  std::printf("## Effect on a map layer: Manhattan model, 1 m, 2 m, 2026-04-27T23:30 GPST\n\n");
  std::printf(
      "| orbits | satellites (extrapolated) | median orbit offset (m) | pairs | class differs | "
      "wall differs | extra path change, same wall: median / max (m) |\n"
      "|---|---|---|---|---|---|---|\n");
  struct Case {
    const char* label;
    const char* cutoff;
  };
  for (const Case& c :
       {Case{"extrapolated from records before 11:30 (+12 h)", "11:30:00"},
        Case{"extrapolated from the records before 00:30 (+23 to +23.5 h)", "00:30:00"}}) {
    const geo::GpsTime cutoff = geo::parse_iso8601(std::string("2026-04-27T") + c.cutoff + " GPST");
    const gnss::NavigationSet nav = records_before(path, cutoff, 24.0);
    int extrapolated = 0;
    const auto forecast = sky(nav, l, t, &extrapolated);
    // The satellites in both skies, in the same order.
    std::vector<raytrace::Vec3> a, b;
    std::vector<double> offsets;
    for (const auto& [id, p] : truth) {
      auto it = forecast.find(id);
      if (it == forecast.end()) continue;
      a.push_back(p);
      b.push_back(it->second);
      offsets.push_back((p - it->second).norm());
    }
    raytrace::GridResult ra, rb;
    engine->trace_grid(l.grid, a, ra);
    engine->trace_grid(l.grid, b, rb);
    std::size_t pairs = 0, cls = 0, wall = 0;
    std::vector<double> extra;
    for (std::size_t s = 0; s < a.size(); ++s) {
      for (std::size_t cell = 0; cell < ra.cells; ++cell) {
        if (ra.inside[cell]) continue;
        const std::size_t k = ra.at(s, cell);
        ++pairs;
        cls += ra.cls[k] != rb.cls[k];
        wall += ra.wall[k] != rb.wall[k];
        if (ra.wall[k] >= 0 && ra.wall[k] == rb.wall[k])
          extra.push_back(std::abs(static_cast<double>(ra.extra_path_m[k] - rb.extra_path_m[k])));
      }
    }
    std::printf("| %s | %zu of %zu (%d) | %.0f | %zu | %.4f %% | %.4f %% | %.4f / %.3f |\n",
                c.label, a.size(), truth.size(), extrapolated, quantile(offsets, 0.5), pairs,
                100.0 * static_cast<double>(cls) / static_cast<double>(pairs),
                100.0 * static_cast<double>(wall) / static_cast<double>(pairs),
                quantile(extra, 0.5), quantile(extra, 1.0));
  }
  std::printf("\n");
}

}  // namespace

int main() {
  orbit_growth();
  map_effect();
  return 0;
}
