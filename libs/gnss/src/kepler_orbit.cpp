// Keplerian broadcast orbits: IS-GPS-200 Table 20-IV (GPS, QZSS, IRNSS), Galileo OS SIS ICD
// section 5.1.1, BDS-SIS-ICD section 5.2.4 (including the GEO transformation); the civil
// messages' drifting semi-major axis and mean motion from IS-GPS-200 Table 30-II (CNAV,
// CNAV-2) and BDS-SIS-ICD-B1C section 7.8 (B-CNAV), which reduce to the legacy equations when
// a_dot and delta_n_dot are 0.
#include <cmath>

#include "canyon/geo/constellation.hpp"
#include "canyon/geo/ellipsoid.hpp"
#include "canyon/gnss/orbit.hpp"

namespace canyon::gnss {
namespace {

struct KeplerPosition {
  Eigen::Vector3d position;
  double eccentric_anomaly;
};

KeplerPosition kepler_position(const KeplerEphemeris& eph, geo::GpsTime t) {
  const OrbitConstants k = orbit_constants(eph.sat.system);
  const double a0 = eph.sqrt_a * eph.sqrt_a;
  const double tk = t - eph.toe;
  // Legacy messages: a_dot = delta_n_dot = 0, so a == a0 and n is the legacy mean motion bit
  // for bit (x + 0.0 == x).
  const double a = a0 + eph.a_dot * tk;
  const double n = std::sqrt(k.mu / (a0 * a0 * a0)) + (eph.delta_n + 0.5 * eph.delta_n_dot * tk);
  const double m = eph.m0 + n * tk;

  // Newton iteration on Kepler's equation; converges quadratically for e < 0.1.
  double ecc_anomaly = m;
  for (int i = 0; i < 30; ++i) {
    const double step =
        (ecc_anomaly - eph.e * std::sin(ecc_anomaly) - m) / (1.0 - eph.e * std::cos(ecc_anomaly));
    ecc_anomaly -= step;
    if (std::abs(step) < 1e-15) break;
  }
  const double sin_e = std::sin(ecc_anomaly), cos_e = std::cos(ecc_anomaly);
  const double nu = std::atan2(std::sqrt(1.0 - eph.e * eph.e) * sin_e, cos_e - eph.e);
  const double phi = nu + eph.omega;
  const double s2 = std::sin(2 * phi), c2 = std::cos(2 * phi);
  const double u = phi + eph.cus * s2 + eph.cuc * c2;
  const double r = a * (1.0 - eph.e * cos_e) + eph.crs * s2 + eph.crc * c2;
  const double inc = eph.i0 + eph.idot * tk + eph.cis * s2 + eph.cic * c2;
  const double xp = r * std::cos(u), yp = r * std::sin(u);

  Eigen::Vector3d pos;
  if (is_beidou_geo(eph.sat)) {
    // GEO: node in the inertial-like frame, then rotate by -5 deg about x and w_e*tk about z.
    const double node = eph.omega0 + eph.omega_dot * tk - k.omega_e * eph.toe_sow;
    const double cn = std::cos(node), sn = std::sin(node);
    const Eigen::Vector3d g(xp * cn - yp * std::cos(inc) * sn, xp * sn + yp * std::cos(inc) * cn,
                            yp * std::sin(inc));
    const double f = -5.0 * geo::kDegToRad;
    const double z = k.omega_e * tk;
    const double cf = std::cos(f), sf = std::sin(f), cz = std::cos(z), sz = std::sin(z);
    // Rz(z) * Rx(f) * g with Rx(f) = [[1,0,0],[0,cf,sf],[0,-sf,cf]],
    // Rz(z) = [[cz,sz,0],[-sz,cz,0],[0,0,1]].
    const Eigen::Vector3d rx(g.x(), cf * g.y() + sf * g.z(), -sf * g.y() + cf * g.z());
    pos = Eigen::Vector3d(cz * rx.x() + sz * rx.y(), -sz * rx.x() + cz * rx.y(), rx.z());
  } else {
    const double node = eph.omega0 + (eph.omega_dot - k.omega_e) * tk - k.omega_e * eph.toe_sow;
    const double cn = std::cos(node), sn = std::sin(node);
    pos = Eigen::Vector3d(xp * cn - yp * std::cos(inc) * sn, xp * sn + yp * std::cos(inc) * cn,
                          yp * std::sin(inc));
  }
  return {pos, ecc_anomaly};
}

}  // namespace

OrbitConstants orbit_constants(System system) {
  switch (system) {
    case System::Galileo:
      return {3.986004418e14, 7.2921151467e-5};
    case System::BeiDou:
      return {3.986004418e14, 7.292115e-5};
    case System::GLONASS:
      return {3.986004418e14, 7.292115e-5};
    default:
      return {3.986005e14, 7.2921151467e-5};  // GPS, QZSS, IRNSS, SBAS
  }
}

bool is_beidou_geo(const SatelliteId& sat) {
  return sat.system == System::BeiDou && geo::is_beidou_geo_prn(sat.prn);
}

SatelliteState evaluate(const KeplerEphemeris& eph, geo::GpsTime t) {
  const KeplerPosition now = kepler_position(eph, t);
  // Velocity by a symmetric difference: exact to ~1e-6 m/s for a 1 s baseline on these orbits.
  const Eigen::Vector3d ahead = kepler_position(eph, t + 0.5).position;
  const Eigen::Vector3d behind = kepler_position(eph, t - 0.5).position;

  const OrbitConstants k = orbit_constants(eph.sat.system);
  const double f_rel = -2.0 * std::sqrt(k.mu) / (kSpeedOfLight * kSpeedOfLight);
  const double dt = t - eph.toc;
  SatelliteState state;
  state.position = now.position;
  state.velocity = ahead - behind;
  state.clock_s = eph.af0 + eph.af1 * dt + eph.af2 * dt * dt +
                  f_rel * eph.e * eph.sqrt_a * std::sin(now.eccentric_anomaly);
  return state;
}

SatelliteState evaluate(const Ephemeris& eph, geo::GpsTime t) {
  return std::visit([t](const auto& e) { return evaluate(e, t); }, eph);
}

SatelliteId satellite_of(const Ephemeris& eph) {
  return std::visit([](const auto& e) { return e.sat; }, eph);
}

geo::GpsTime reference_epoch(const Ephemeris& eph) {
  struct Visitor {
    geo::GpsTime operator()(const KeplerEphemeris& e) const { return e.toe; }
    geo::GpsTime operator()(const GlonassEphemeris& e) const { return e.tb; }
    geo::GpsTime operator()(const SbasEphemeris& e) const { return e.t0; }
  };
  return std::visit(Visitor{}, eph);
}

double validity_of(const Ephemeris& eph) {
  return std::visit([](const auto& e) { return e.validity_s; }, eph);
}

bool is_healthy(const Ephemeris& eph) {
  return std::visit([](const auto& e) { return e.healthy; }, eph);
}

bool usable_signal_health(System system, int health, int galileo_data_source) {
  switch (system) {
    case System::QZSS:
      return (health & 0x30) == 0;
    case System::Galileo: {
      const bool fnav = (galileo_data_source & 0x2) != 0 && (galileo_data_source & 0x5) == 0;
      return (health & (fnav ? 0x38 : 0x07)) == 0;
    }
    default:
      return health == 0;
  }
}

int line_of(const Ephemeris& eph) {
  return std::visit([](const auto& e) { return e.line; }, eph);
}

}  // namespace canyon::gnss
