#include "canyon/receiver/receiver_model.hpp"

#include <algorithm>
#include <cmath>

#include "canyon/geo/ellipsoid.hpp"

namespace canyon::receiver {
namespace {

constexpr int kLevels = 40;          // Fresnel envelopes at 1, 2, ..., 40 dB
constexpr int kFresnelSteps = 2000;  // sin(grazing) in [0, 1]

std::vector<Signal> signals_used(const ReceiverSettings& s) {
  if (!s.per_signal) return {Signal::L1CA};
  std::vector<Signal> out = {Signal::L1CA, Signal::E1, Signal::B1I, Signal::G1};
  if (s.dual_frequency) out.push_back(Signal::L5);
  return out;
}

ReceiverConfig config_for(const ReceiverSettings& s, Signal signal, double attenuation_db) {
  ReceiverConfig c = s.correlator_config();
  c.signal = signal;
  c.attenuation_db = attenuation_db;
  const SignalSpec& spec = signal_spec(signal);
  if (spec.segments_a > 1) c.spacing_chips = s.spacing_boc_chips;
  if (spec.l5_band) c.bandwidth_mhz = s.bandwidth_l5_mhz;
  return c;
}

}  // namespace

ReceiverModel::ReceiverModel(const ReceiverSettings& s)
    : settings_(s), antenna_(&builtin_antennas().at(static_cast<std::size_t>(s.antenna))) {
  noise_dbw_hz_ = noise_density_dbw_hz(s.antenna_noise_k, s.noise_figure_db);
  const Material& material = materials().at(static_cast<std::size_t>(s.wall_material));
  for (Signal sig : signals_used(s)) {
    const int k = static_cast<int>(sig);
    // One correlation function for all of the signal's envelopes (only the attenuation differs).
    const ReceiverConfig fixed = config_for(s, sig, s.attenuation_db);
    const CorrelationFunction correlation(fixed.signal, fixed.bandwidth_mhz);
    fixed_[k] = std::make_unique<MultipathEnvelope>(fixed, correlation);
    // (GLONASS L1OF at its nominal carrier: each satellite's FDMA channel moves it by < 0.5 %,
    // which changes the phase's rate, not its distribution over epochs.)
    wavelength_m_[static_cast<std::size_t>(k)] = carrier_wavelength_m(sig);
    if (!per_reflection()) continue;
    for (int level = 1; level <= kLevels; ++level)
      levels_[k].emplace_back(config_for(s, sig, level), correlation);
    if (!fresnel()) continue;
    const double carrier_mhz = signal_spec(sig).carrier_mhz;
    const auto eps = relative_permittivity(material, carrier_mhz);
    for (int i = 0; i <= kFresnelSteps; ++i) {
      const double sin_g = static_cast<double>(i) / kFresnelSteps;
      const CircularReflection r = circular_reflection(eps, sin_g);
      const double rough = roughness_power_factor(s.wall_roughness_m, sin_g, carrier_mhz);
      co_[k].push_back(r.co * rough);
      cross_[k].push_back(r.cross * rough);
    }
  }
}

ReceiverModel::~ReceiverModel() = default;

const MultipathEnvelope& ReceiverModel::envelope(Signal s) const {
  const auto& e = fixed_[static_cast<int>(s)];
  return e ? *e : *fixed_[static_cast<int>(Signal::L1CA)];
}

double ReceiverModel::direct_cn0_dbhz(char system, Signal s, double el, double range_m) const {
  if (settings_.cn0_model == Cn0Source::Simple)
    return signal_cn0_dbhz(settings_.cn0(), el, range_m, false, 0.0);
  // The ICD's minimum holds at the worst geometry: the range at its reference elevation on this
  // satellite's orbit. Free-space loss scales it to the real range.
  const SignalPower p = icd_power(system, s);
  const double ref_range =
      range_at_elevation(orbit_radius(range_m, el), p.reference_elevation_deg * M_PI / 180.0);
  double received = p.min_dbw + 20.0 * std::log10(ref_range / range_m);
  if (settings_.cn0_component == Cn0Component::Pilot) received += 10.0 * std::log10(p.pilot_share);
  return received + antenna_->rhcp(std::max(0.0, el)) - noise_dbw_hz_ -
         settings_.implementation_loss_db;
}

double ReceiverModel::cross_polar_ratio(double el) const {
  const double e = std::max(0.0, el);
  return std::pow(10.0, (antenna_->lhcp(e) - antenna_->rhcp(e)) / 10.0);
}

double ReceiverModel::reflection_loss_db(Signal s, double el, double sin_grazing) const {
  return reflection_loss_db_at(s, cross_polar_ratio(el), sin_grazing);
}

std::pair<double, double> ReceiverModel::fresnel_powers(Signal s, double sin_grazing) const {
  const int k = static_cast<int>(s);
  const auto& co = co_[k].empty() ? co_[0] : co_[k];
  const auto& cross = cross_[k].empty() ? cross_[0] : cross_[k];
  const double x = std::clamp(sin_grazing, 0.0, 1.0) * kFresnelSteps;
  const auto i = std::min(static_cast<std::size_t>(x), static_cast<std::size_t>(kFresnelSteps - 1));
  const double f = x - static_cast<double>(i);
  return {co[i] + f * (co[i + 1] - co[i]), cross[i] + f * (cross[i + 1] - cross[i])};
}

double ReceiverModel::reflection_loss_db_at(Signal s, double lhcp_rel, double sin_grazing) const {
  if (!fresnel()) return settings_.attenuation_db;
  const auto [c, xp] = fresnel_powers(s, sin_grazing);
  const double kept = c + xp * lhcp_rel;
  return kept > 0 ? -10.0 * std::log10(kept) : 200.0;
}

double ReceiverModel::double_reflection_loss_db_at(Signal s, double lhcp_rel, double sin_first,
                                                   double sin_second) const {
  if (!fresnel()) return 2.0 * settings_.attenuation_db;
  // A bounce keeps a hand's power in that hand (co) or turns it to the other (cross), the same
  // coefficients for either hand: after two, RHCP holds co co + cross cross of the RHCP sent.
  const auto [c1, x1] = fresnel_powers(s, sin_first);
  const auto [c2, x2] = fresnel_powers(s, sin_second);
  const double kept = (c1 * c2 + x1 * x2) + (c1 * x2 + x1 * c2) * lhcp_rel;
  return kept > 0 ? -10.0 * std::log10(kept) : 200.0;
}

double ReceiverModel::multipath_error_m(Signal s, double extra_m, double loss_db) const {
  const int k = static_cast<int>(s);
  if (levels_[k].empty()) return envelope(s).error_m(extra_m);
  EnvelopeBound bound = settings_.envelope_bound;
  if (carrier_phase()) {
    // a = alpha cos(theta), theta = pi - 2 pi extra / lambda: |a| is alpha |c| (|c| dB more
    // loss), its sign the side of the envelope.
    const double c =
        -std::cos(2.0 * geo::kPi * extra_m / wavelength_m_[static_cast<std::size_t>(k)]);
    if (!(std::abs(c) > 1e-12)) return 0.0;  // in quadrature: no code error
    loss_db -= 20.0 * std::log10(std::abs(c));
    bound = c > 0 ? EnvelopeBound::InPhase : EnvelopeBound::OutOfPhase;
  }
  const auto& lv = levels_[k];
  if (loss_db >= kLevels) {
    // Proportional to the amplitude ratio below the last level.
    return lv.back().error_m(extra_m, bound) * std::pow(10.0, -(loss_db - kLevels) / 20.0);
  }
  const double x = std::max(loss_db, 1.0) - 1.0;  // level index, fractional
  const auto i = std::min(static_cast<std::size_t>(x), lv.size() - 2);
  const double f = x - static_cast<double>(i);
  const double a = lv[i].error_m(extra_m, bound), b = lv[i + 1].error_m(extra_m, bound);
  return a + f * (b - a);
}

double ReceiverModel::dll_noise_m(Signal s, double cn0_dbhz) const {
  const double c = std::pow(10.0, cn0_dbhz / 10.0);  // C/N0 in Hz
  const SignalSpec& spec = signal_spec(s);
  const double d = spec.segments_a > 1 ? settings_.spacing_boc_chips : settings_.spacing_chips;
  const double t = settings_.coherent_ms * 1e-3;
  const double chips2 =
      settings_.dll_bandwidth_hz * d / (2.0 * c) * (1.0 + 2.0 / (t * (2.0 - d) * c));
  return std::sqrt(chips2) * chip_length_m(s);
}

double ReceiverModel::pseudorange_variance_m2(Signal s, double cn0_dbhz, double el) const {
  const double dll = dll_noise_m(s, cn0_dbhz);
  const double sin_el = std::max(std::sin(el), 0.05);  // 3 deg: keeps the variance finite
  const double ure = settings_.sigma_ure_m / sin_el;
  return dll * dll + ure * ure;
}

bool ReceiverModel::usable(double cn0) const {
  if (!(cn0 >= settings_.tracking_threshold_dbhz)) return false;
  return settings_.signals != SignalTreatment::Cn0Mask || cn0 >= settings_.cn0_mask_dbhz;
}

}  // namespace canyon::receiver
