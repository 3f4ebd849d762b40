#pragma once
// Broadcast navigation records as read from RINEX, in canyon's own types. Every time is an
// absolute GPST instant (converted from the system's own scale when read); `toe_sow` keeps the
// system-time seconds of week the orbit equations need.

#include <Eigen/Core>
#include <variant>

#include "canyon/geo/time.hpp"
#include "canyon/gnss/satellite.hpp"

namespace canyon::gnss {

// GPS, QZSS, IRNSS (IS-GPS-200 Table 20-IV), Galileo (OS SIS ICD 5.1.1), BeiDou (BDS-SIS-ICD).
struct KeplerEphemeris {
  SatelliteId sat;
  geo::GpsTime toc;    // clock reference epoch
  geo::GpsTime toe;    // orbit reference epoch
  double toe_sow = 0;  // toe in seconds of the system's own week
  double af0 = 0, af1 = 0, af2 = 0;
  double crs = 0, delta_n = 0, m0 = 0;
  double cuc = 0, e = 0, cus = 0, sqrt_a = 0;
  double cic = 0, omega0 = 0, cis = 0;
  double i0 = 0, crc = 0, omega = 0, omega_dot = 0;
  double idot = 0;
  // The civil messages (GPS/QZSS CNAV and CNAV-2, BeiDou B-CNAV1/2/3) let the semi-major axis
  // and the mean-motion difference drift linearly from toe (IS-GPS-200 Table 30-II, BDS-SIS-ICD
  // B1C section 7.8); the legacy messages have neither, and these stay 0.
  double a_dot = 0;        // [m/s]
  double delta_n_dot = 0;  // [rad/s^2]
  double tgd = 0;   // GPS TGD / Galileo BGD E5a-E1 / BeiDou TGD1 (B-CNAV: TGD of its pilot) [s]
  double tgd2 = 0;  // Galileo BGD E5b-E1 / BeiDou TGD2 (legacy records) [s]
  int iode = 0;
  int health = 0;            // raw health word as broadcast
  bool healthy = true;       // usable for the open L1/E1/B1 signal (see usable_signal_health)
  int data_source = 0;       // Galileo: I/NAV (bits 0, 2) or F/NAV (bit 1)
  double validity_s = 7200;  // half the fit interval: usable for |t - toe| <= validity_s
  int line = 0;              // line of the record in its file (diagnostics)
};

// GLONASS: PZ-90 state vector at tb, integrated per the GLONASS ICD (Appendix A.3.1.2).
struct GlonassEphemeris {
  SatelliteId sat;
  geo::GpsTime tb;
  double minus_tau_n = 0;                 // -TauN [s], as RINEX stores it
  double gamma_n = 0;                     // relative frequency bias
  Eigen::Vector3d position{0, 0, 0};      // [m]
  Eigen::Vector3d velocity{0, 0, 0};      // [m/s]
  Eigen::Vector3d acceleration{0, 0, 0};  // luni-solar [m/s^2]
  int health = 0;
  bool healthy = true;
  int frequency_number = 0;
  double validity_s = 1800;
  int line = 0;
};

// SBAS GEO: ECEF position, velocity and acceleration at t0 (RINEX 3 'S' records).
struct SbasEphemeris {
  SatelliteId sat;
  geo::GpsTime t0;
  double af0 = 0, af1 = 0;
  Eigen::Vector3d position{0, 0, 0};
  Eigen::Vector3d velocity{0, 0, 0};
  Eigen::Vector3d acceleration{0, 0, 0};
  int health = 0;
  bool healthy = true;
  double validity_s = 360;
  int line = 0;
};

// Whether a raw health word allows the open-service L1-band signal canyon models (GPS L1 C/A,
// Galileo E1, BeiDou B1I, QZSS L1 C/A, GLONASS L1OF, NavIC SPS, SBAS L1):
//   GPS, BeiDou (SatH1), GLONASS (Bn), IRNSS: 0 is healthy, anything else is not;
//   QZSS LNAV: bits 0x20 (L1 data) and 0x10 (L1 C/A) must be clear; the others flag
//   L2/L5/L1C/L1C-B; Galileo: I/NAV records need E1-B DVS and HS clear (bits 0-2), F/NAV records
//   E5a (bits 3-5); SBAS: only 0 (the RINEX SBAS health bit mask is not decoded, so anything else
//   is refused).
bool usable_signal_health(System system, int health, int galileo_data_source = 0);

using Ephemeris = std::variant<KeplerEphemeris, GlonassEphemeris, SbasEphemeris>;

SatelliteId satellite_of(const Ephemeris& eph);
// Reference epoch used to pick the record nearest in time (toe, tb or t0).
geo::GpsTime reference_epoch(const Ephemeris& eph);
double validity_of(const Ephemeris& eph);
bool is_healthy(const Ephemeris& eph);
int line_of(const Ephemeris& eph);

}  // namespace canyon::gnss
