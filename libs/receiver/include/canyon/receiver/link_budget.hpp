#pragma once
// C/N0 of a received signal from a link budget, and the power a wall's specular reflection
// keeps:
//
//   C/N0 = P_min(system, signal) + 20 log10(R_ref / R) + G_rhcp(el) - N0 - L_impl
//
// P_min is the ICD's minimum received power for a 0 dBic antenna, specified at the worst
// geometry, taken as the range R_ref at the ICD's reference elevation (5 deg, Galileo 10 deg);
// the free-space loss at the real range R scales it. N0 = k (T_ant + 290 K (F - 1)).
//
// A reflection off a wall of relative permittivity eps at grazing angle g (sin g = |los . n|,
// n the wall's horizontal normal) splits the incident RHCP wave into a co-polar (RHCP) and a
// cross-polar (LHCP) part:
//   G_v = (eps sin g - sqrt(eps - cos^2 g)) / (eps sin g + sqrt(eps - cos^2 g))   (parallel)
//   G_h = (sin g - sqrt(eps - cos^2 g)) / (sin g + sqrt(eps - cos^2 g))           (perpendicular)
//   co = (G_v + G_h) / 2,  cross = (G_v - G_h) / 2
// (grazing: all co-polar, |co| = 1; normal incidence: all cross-polar, |cross| = (sqrt eps - 1)
// / (sqrt eps + 1)). The antenna takes |co|^2 G_rhcp + |cross|^2 G_lhcp at the reflection's
// elevation (a vertical wall keeps the elevation). Materials: ITU-R P.2040-3 Table 3,
// eps = a f^b - j 17.98 c f^d / f (f in GHz).

#include <complex>
#include <string>
#include <vector>

#include "canyon/receiver/signal.hpp"

namespace canyon::receiver {

struct AntennaPattern {
  std::string name, description;
  std::vector<double> elevation_deg, rhcp_dbic, lhcp_dbic;
  double rhcp(double elevation_rad) const;  // dBic, linear in elevation, clamped at the ends
  double lhcp(double elevation_rad) const;
};
// datasets/antenna_patterns.toml, compiled in; throws InputError naming the source and line.
std::vector<AntennaPattern> read_antenna_patterns(const std::string& toml_text,
                                                  const std::string& source);
const std::vector<AntennaPattern>& builtin_antennas();  // geodetic, patch, phone
std::vector<std::string> builtin_antenna_names();

struct Material {
  const char* name;
  double a, b, c, d;  // ITU-R P.2040-3: eps' = a f^b, sigma = c f^d S/m (f in GHz)
};
const std::vector<Material>& materials();  // concrete, brick, glass, wood, metal
std::vector<std::string> material_names();
std::complex<double> relative_permittivity(const Material& m, double frequency_mhz);

struct CircularReflection {
  double co = 0, cross = 0;  // power coefficients |co|^2 and |cross|^2
};
// RHCP incident at grazing angle with sine `sin_grazing` in [0, 1].
CircularReflection circular_reflection(std::complex<double> eps, double sin_grazing);

// The power fraction the specular reflection keeps off a surface of RMS relief `rms_m`
// (Rayleigh roughness; Ament / Beckmann-Spizzichino, e.g. Rappaport, Wireless Communications,
// sec. 4.8): the amplitude factor exp(-8 (pi rms sin g / lambda)^2), squared.
double roughness_power_factor(double rms_m, double sin_grazing, double frequency_mhz);

// Loss of a single knife edge [dB] against free space for the Fresnel-Kirchhoff parameter v:
// ITU-R P.526-15 eq. (31), J(v) = 6.9 + 20 log10(sqrt((v - 0.1)^2 + 1) + v - 0.1) for v > -0.78,
// 0 below (accurate to ~1 dB against the Fresnel integrals).
double knife_edge_loss_db(double v);

// Minimum received power [dBW] (ICD, 0 dBic antenna, data + pilot where both exist), the
// elevation it is specified at, and the pilot component's share of it (1 for a signal with a
// single component), for a signal of a system (RINEX letter).
struct SignalPower {
  double min_dbw = -158.5;
  double reference_elevation_deg = 5.0;
  double pilot_share = 1.0;
};
SignalPower icd_power(char system, Signal signal);

// Noise density [dBW/Hz] of antenna temperature T_ant [K] and receiver noise figure F [dB].
double noise_density_dbw_hz(double antenna_temperature_k, double noise_figure_db);

// Range [m] to a satellite at `elevation_rad` on an orbit of geocentric radius `orbit_radius_m`
// from a receiver on a sphere of the Earth's mean radius; and the orbit radius from a range.
double range_at_elevation(double orbit_radius_m, double elevation_rad);
double orbit_radius(double range_m, double elevation_rad);

}  // namespace canyon::receiver
