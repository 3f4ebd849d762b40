#include "canyon/receiver/link_budget.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>

#include "builtin_profiles.hpp"
#include "canyon/core/error.hpp"
#include "canyon/geo/ellipsoid.hpp"
#include "canyon/receiver/settings_toml.hpp"

namespace canyon::receiver {
namespace {

constexpr double kEarthRadiusM = 6371000.0;  // mean: the receiver's distance from the centre
constexpr double kBoltzmann = 1.380649e-23;

double interpolate(const std::vector<double>& x, const std::vector<double>& y, double v) {
  if (v <= x.front()) return y.front();
  if (v >= x.back()) return y.back();
  const auto it = std::upper_bound(x.begin(), x.end(), v);
  const std::size_t i = static_cast<std::size_t>(it - x.begin());
  const double f = (v - x[i - 1]) / (x[i] - x[i - 1]);
  return y[i - 1] + f * (y[i] - y[i - 1]);
}

std::vector<double> number_array(const toml::table& t, const char* key, const std::string& source,
                                 const std::string& label) {
  const toml::node* n = t.get(key);
  const long line = static_cast<long>(t.source().begin.line);
  if (!n) throw InputError(source, line, label + ": missing " + key);
  const toml::array* a = n->as_array();
  const long at = static_cast<long>(n->source().begin.line);
  if (!a) throw InputError(source, at, label + ": " + key + " must be an array of numbers");
  std::vector<double> out;
  for (const auto& e : *a) {
    const auto d = e.value<double>();
    if (!d || !std::isfinite(*d))
      throw InputError(source, at, label + ": " + key + " must be an array of numbers");
    out.push_back(*d);
  }
  return out;
}

}  // namespace

double AntennaPattern::rhcp(double el) const {
  return interpolate(elevation_deg, rhcp_dbic, el * 180.0 / geo::kPi);
}
double AntennaPattern::lhcp(double el) const {
  return interpolate(elevation_deg, lhcp_dbic, el * 180.0 / geo::kPi);
}

std::vector<AntennaPattern> read_antenna_patterns(const std::string& text,
                                                  const std::string& source) {
  const toml::table root = parse_toml(text, source);
  std::vector<AntennaPattern> out;
  for (const auto& [k, node] : root) {
    AntennaPattern p;
    p.name = std::string(k.str());
    const std::string label = "antenna '" + p.name + "'";
    const toml::table* t = node.as_table();
    const long line = static_cast<long>(node.source().begin.line);
    if (!t) throw InputError(source, line, label + ": expected a table [NAME]");
    p.description = t->get("description") ? t->get("description")->value_or(std::string()) : "";
    p.elevation_deg = number_array(*t, "elevation_deg", source, label);
    p.rhcp_dbic = number_array(*t, "rhcp_dbic", source, label);
    p.lhcp_dbic = number_array(*t, "lhcp_dbic", source, label);
    const std::size_t n = p.elevation_deg.size();
    if (n < 2 || p.rhcp_dbic.size() != n || p.lhcp_dbic.size() != n)
      throw InputError(
          source, line,
          label + ": elevation_deg, rhcp_dbic and lhcp_dbic need the same length >= 2");
    for (std::size_t i = 0; i < n; ++i) {
      const double e = p.elevation_deg[i];
      if (e < 0 || e > 90 || (i > 0 && !(e > p.elevation_deg[i - 1])))
        throw InputError(source, line,
                         label + ": elevation_deg must increase strictly within [0, 90]");
    }
    out.push_back(std::move(p));
  }
  return out;
}

const std::vector<AntennaPattern>& builtin_antennas() {
  static const std::vector<AntennaPattern> antennas =
      read_antenna_patterns(builtin_antennas_toml(), "datasets/antenna_patterns.toml (built in)");
  return antennas;
}

std::vector<std::string> builtin_antenna_names() {
  std::vector<std::string> names;
  for (const auto& a : builtin_antennas()) names.push_back(a.name);
  return names;
}

const std::vector<Material>& materials() {
  // ITU-R P.2040-3 (08/2023) Table 3; each valid from 1 GHz (glass, wood: 0.1 GHz) upwards.
  static const std::vector<Material> m = {
      {"concrete", 5.24, 0.0, 0.0462, 0.7822}, {"brick", 3.91, 0.0, 0.0238, 0.16},
      {"glass", 6.31, 0.0, 0.0036, 1.3394},    {"wood", 1.99, 0.0, 0.0047, 1.0718},
      {"metal", 1.0, 0.0, 1e7, 0.0},
  };
  return m;
}

std::vector<std::string> material_names() {
  std::vector<std::string> names;
  for (const auto& m : materials()) names.emplace_back(m.name);
  return names;
}

std::complex<double> relative_permittivity(const Material& m, double frequency_mhz) {
  const double f = frequency_mhz / 1000.0;
  const double sigma = m.c * std::pow(f, m.d);
  return {m.a * std::pow(f, m.b), -17.98 * sigma / f};
}

CircularReflection circular_reflection(std::complex<double> eps, double sin_g) {
  sin_g = std::clamp(sin_g, 0.0, 1.0);
  const double cos2 = 1.0 - sin_g * sin_g;
  const std::complex<double> root = std::sqrt(eps - cos2);
  const std::complex<double> gv = (eps * sin_g - root) / (eps * sin_g + root);
  const std::complex<double> gh = (sin_g - root) / (sin_g + root);
  return {std::norm(0.5 * (gv + gh)), std::norm(0.5 * (gv - gh))};
}

double roughness_power_factor(double rms_m, double sin_g, double frequency_mhz) {
  const double lambda = 299792458.0 / (frequency_mhz * 1e6);
  const double x = geo::kPi * rms_m * sin_g / lambda;
  const double amplitude = std::exp(-8.0 * x * x);
  return amplitude * amplitude;
}

double knife_edge_loss_db(double v) {
  if (v <= -0.78) return 0.0;
  const double a = v - 0.1;
  return 6.9 + 20.0 * std::log10(std::sqrt(a * a + 1.0) + a);
}

SignalPower icd_power(char system, Signal s) {
  // Minimum received power, 0 dBic (RHCP) user antenna, total of data and pilot components:
  // IS-GPS-200N Table 3-Va (L1 C/A -158.5 dBW, el >= 5 deg); IS-GPS-705 (L5: I5 and Q5 -157.9
  // each, IIF/III); IS-QZSS-PNT (as GPS); Galileo OS SIS ICD 2.1 sec. 2.3.1 (E1 -157.0, E5a
  // -155.0, el 10 deg); BDS SIS ICD B1I 3.0 (-163.0), B1C 1.0 (-159.0), B2a 1.0 (-156.0 total);
  // GLONASS ICD L1OF 5.1 (-161.0).
  // Pilot shares: E1-B/E1-C and E5a-I/E5a-Q split the power equally (Galileo OS SIS ICD 2.1
  // sec. 2.3); GPS/QZSS I5/Q5 are equal (the two -157.9 above); B1C puts 3/4 in its pilot
  // (BDS SIS ICD B1C 1.0, data : pilot = 1 : 3); B2a splits it equally (B2a ICD 1.0).
  switch (s) {
    case Signal::L1CA:
      return {-158.5, 5.0, 1.0};
    case Signal::E1:
      return {-157.0, 10.0, 0.5};
    case Signal::B1I:
      return {-163.0, 5.0, 1.0};
    case Signal::B1C:
      return {-159.0, 5.0, 0.75};
    case Signal::G1:
      return {-161.0, 5.0, 1.0};
    case Signal::L5:
      if (system == 'E') return {-155.0, 10.0, 0.5};
      if (system == 'C') return {-156.0, 5.0, 0.5};
      return {-154.9, 5.0, 0.5};
  }
  return {};
}

double noise_density_dbw_hz(double antenna_temperature_k, double noise_figure_db) {
  const double t = antenna_temperature_k + 290.0 * (std::pow(10.0, noise_figure_db / 10.0) - 1.0);
  return 10.0 * std::log10(kBoltzmann * t);
}

double range_at_elevation(double r, double el) {
  const double re = kEarthRadiusM;
  const double c = re * std::cos(el);
  return std::sqrt(r * r - c * c) - re * std::sin(el);
}

double orbit_radius(double range_m, double el) {
  const double re = kEarthRadiusM;
  return std::sqrt(re * re + range_m * range_m + 2 * re * range_m * std::sin(el));
}

}  // namespace canyon::receiver
