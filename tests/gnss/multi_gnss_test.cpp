// Every constellation of the shared mixed RINEX 3.04 file (2026-04-27) yields physical orbits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "canyon/geo/ellipsoid.hpp"
#include "canyon/gnss/nav_file.hpp"
#include "canyon/gnss/rinex_nav.hpp"
#include "test_data.hpp"

using namespace canyon;
using namespace canyon::gnss;

namespace {

const RinexNavFile& brdm() {
  static const RinexNavFile file =
      read_rinex_nav(test::shared("gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz"));
  return file;
}

// Orbit classes with their nominal radius [km]; the median of each must be within 1 % of it.
// Galileo E14/E18 are in eccentric (e = 0.16) orbits and widen the Galileo spread, not the
// median.
std::string orbit_class(const Ephemeris& e) {
  const SatelliteId sat = satellite_of(e);
  switch (sat.system) {
    case System::GPS:
      return "GPS";
    case System::GLONASS:
      return "GLONASS";
    case System::Galileo:
      return "Galileo";
    case System::BeiDou: {
      const auto& k = std::get<KeplerEphemeris>(e);
      return k.sqrt_a * k.sqrt_a > 35e6 ? "IGSO/GEO" : "BeiDou MEO";
    }
    case System::QZSS:
    case System::IRNSS:
    case System::SBAS:
      return "IGSO/GEO";
  }
  return "?";
}

}  // namespace

TEST(MultiGnss, EveryConstellationPresentAndReadable) {
  std::map<System, std::size_t> sats;
  std::map<SatelliteId, int> seen;
  for (const auto& r : brdm().records) seen[satellite_of(r)]++;
  for (const auto& [sat, _] : seen) sats[sat.system]++;
  // Counts from the file's description in ../shared/README.md.
  EXPECT_EQ(sats[System::GPS], 31u);
  EXPECT_EQ(sats[System::GLONASS], 27u);
  EXPECT_EQ(sats[System::Galileo], 30u);
  EXPECT_EQ(sats[System::BeiDou], 36u);
  EXPECT_EQ(sats[System::QZSS], 5u);
  EXPECT_EQ(sats[System::IRNSS], 3u);
  EXPECT_EQ(sats[System::SBAS], 17u);
}

TEST(MultiGnss, OrbitRadiiAndClocksArePhysical) {
  const std::map<std::string, double> nominal_km = {{"GPS", 26560},
                                                    {"GLONASS", 25510},
                                                    {"Galileo", 29600},
                                                    {"BeiDou MEO", 27906},
                                                    {"IGSO/GEO", 42164}};
  std::map<std::string, std::vector<double>> radii;
  for (const auto& r : brdm().records) {
    // Evaluate across the record's validity, not only at its epoch.
    const double v = validity_of(r);
    for (double dt : {-v, 0.0, v}) {
      const SatelliteState s = evaluate(r, reference_epoch(r) + dt);
      const double radius_km = s.position.norm() / 1e3;
      const SatelliteId sat = satellite_of(r);
      // QZSS quasi-zenith orbits are eccentric (e = 0.075): apogee 45,300 km, beyond the
      // 42,200 km that bounds the circular orbits of every other class.
      const double upper_km = sat.system == System::QZSS ? 45500 : 42200 * 1.01;
      EXPECT_GT(radius_km, 19000) << sat.to_string() << " line " << line_of(r);
      EXPECT_LT(radius_km, upper_km) << sat.to_string() << " line " << line_of(r);
      // Clocks within +-1 ms, except Galileo: E11, E14, E18 and E19 broadcast af0 of
      // 2.7-4.9 ms in this file (their clocks run that far from GST), so 5 ms there.
      const double clock_bound = sat.system == System::Galileo ? 5e-3 : 1e-3;
      EXPECT_LT(std::abs(s.clock_s), clock_bound) << sat.to_string();
      radii[orbit_class(r)].push_back(radius_km);
    }
  }
  for (const auto& [name, nominal] : nominal_km) {
    auto& v = radii[name];
    ASSERT_FALSE(v.empty()) << name;
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    const double median = v[v.size() / 2];
    std::printf("%-10s %6zu evaluations, median radius %.0f km\n", name.c_str(), v.size(), median);
    EXPECT_NEAR(median, nominal, 0.01 * nominal) << name;
  }
}

// Consecutive broadcast records of a satellite are independent uploads: their clocks, evaluated
// at the same instant between them, agree to < 30 ns (9 m; 60 ns for IRNSS) for healthy records of
// the Keplerian systems. A wrong toc, time scale or relativistic term breaks this by microseconds.
TEST(MultiGnss, ConsecutiveKeplerClocksAgree) {
  std::map<SatelliteId, std::vector<const KeplerEphemeris*>> by_sat;
  for (const auto& r : brdm().records) {
    if (const auto* k = std::get_if<KeplerEphemeris>(&r); k && k->healthy)
      by_sat[k->sat].push_back(k);
  }
  int pairs = 0;
  double worst = 0;
  for (auto& [sat, recs] : by_sat) {
    std::sort(recs.begin(), recs.end(), [](auto* a, auto* b) { return a->toc < b->toc; });
    for (std::size_t i = 0; i + 1 < recs.size(); ++i) {
      const double gap = recs[i + 1]->toc - recs[i]->toc;
      if (gap <= 0 || gap > 7200) continue;
      const geo::GpsTime mid = recs[i]->toc + gap / 2;
      const double d =
          std::abs(evaluate(*recs[i], mid).clock_s - evaluate(*recs[i + 1], mid).clock_s);
      worst = std::max(worst, d);
      // NavIC's broadcast clocks are the least accurate here (one pair at 34 ns): 60 ns for IRNSS.
      const double bound = sat.system == System::IRNSS ? 60e-9 : 30e-9;
      EXPECT_LT(d, bound) << sat.to_string() << " lines " << recs[i]->line << "/"
                          << recs[i + 1]->line;
      ++pairs;
    }
  }
  std::printf("Kepler clocks: %d consecutive pairs, worst disagreement %.2f ns\n", pairs,
              worst * 1e9);
  EXPECT_GT(pairs, 1000);
}

// BeiDou GEO satellites sit at their published longitudes (CSNO: C01 140.0 E, C02 80.0 E,
// C03 110.5 E, C04 160.0 E, C05 58.75 E) within a degree, near the equator. A wrong GEO frame
// rotation moves them by tens of degrees.
TEST(MultiGnss, BeidouGeoSatellitesAtTheirSlots) {
  const std::map<int, double> slots = {{1, 140.0}, {2, 80.0}, {3, 110.5}, {4, 160.0}, {5, 58.75}};
  NavigationSet nav;
  const auto t = geo::parse_iso8601("2026-04-27T12:00:00Z");
  nav.add(brdm().records, brdm().path);
  nav.finalize();
  int checked = 0;
  for (const auto& [prn, lon] : slots) {
    // Use every record of the GEO, healthy or not, at its own epoch.
    for (const auto& r : brdm().records) {
      if (satellite_of(r) != SatelliteId{System::BeiDou, prn}) continue;
      const geo::Geodetic g = geo::to_geodetic(evaluate(r, reference_epoch(r)).position);
      EXPECT_NEAR(g.lon_deg(), lon, 1.0) << "C0" << prn;
      EXPECT_NEAR(g.lat_deg(), 0.0, 6.0) << "C0" << prn;
      ++checked;
    }
  }
  EXPECT_GT(checked, 50);
  EXPECT_TRUE(nav.state({System::BeiDou, 1}, t).has_value());
}

// Two consecutive GLONASS records (30 min apart) integrated to the same instants between them
// agree to < 10 m: a check of the force model and the integrator against the next upload.
TEST(MultiGnss, GlonassConsecutiveRecordsAgree) {
  std::map<SatelliteId, std::vector<const GlonassEphemeris*>> by_sat;
  for (const auto& r : brdm().records) {
    if (const auto* g = std::get_if<GlonassEphemeris>(&r); g && g->healthy) {
      by_sat[g->sat].push_back(g);
    }
  }
  double worst = 0;
  int pairs = 0;
  for (auto& [sat, recs] : by_sat) {
    std::sort(recs.begin(), recs.end(), [](auto* a, auto* b) { return a->tb < b->tb; });
    for (std::size_t i = 0; i + 1 < recs.size(); ++i) {
      const double gap = recs[i + 1]->tb - recs[i]->tb;
      if (gap <= 0 || gap > 1800) continue;
      for (double f = 0; f <= 1.0; f += 0.25) {
        const geo::GpsTime t = recs[i]->tb + f * gap;
        const double d =
            (evaluate(*recs[i], t).position - evaluate(*recs[i + 1], t).position).norm();
        worst = std::max(worst, d);
        EXPECT_LT(d, 10.0) << sat.to_string() << " at +" << f * gap << " s";
      }
      ++pairs;
    }
  }
  std::printf("GLONASS: %d consecutive pairs, worst disagreement %.2f m\n", pairs, worst);
  EXPECT_GT(pairs, 500);
}
