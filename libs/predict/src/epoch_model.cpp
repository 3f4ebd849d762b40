#include "canyon/predict/epoch_model.hpp"

#include <cmath>

#include "canyon/receiver/raim.hpp"

namespace canyon::predict {

using raytrace::SignalClass;
using receiver::SignalTreatment;

EpochModel::EpochModel(const receiver::ReceiverSettings& s,
                       const receiver::MultipathEnvelope& envelope, const EpochSatellites& sats)
    : settings_(s), envelope_(envelope), fixer_(sats.los_enu, sats.systems, s.clock_mode) {
  const std::size_t n = sats.los_enu.size();
  const double mask = s.mask_deg * M_PI / 180.0;
  weight_.resize(n);
  above_mask_.resize(n);
  direct_ok_.assign(n, 1);
  reflected_ok_.assign(n, 1);
  cn0_direct_.assign(n, NAN);
  cn0_reflected_.assign(n, NAN);
  const bool cn0 = s.signals == SignalTreatment::Cn0Mask;
  for (std::size_t i = 0; i < n; ++i) {
    const double el = sats.elevation_rad[i];
    above_mask_[i] = el >= mask;
    const double sin_el = std::sin(el);
    weight_[i] = s.elevation_weights ? sin_el * sin_el : 1.0;
    if (!cn0) continue;
    // A MULTIPATH signal is tracked on its direct component; an NLOS one on the reflection.
    cn0_direct_[i] =
        receiver::signal_cn0_dbhz(s.cn0(), el, sats.range_m[i], false, s.attenuation_db);
    cn0_reflected_[i] =
        receiver::signal_cn0_dbhz(s.cn0(), el, sats.range_m[i], true, s.attenuation_db);
    direct_ok_[i] = cn0_direct_[i] >= s.cn0_mask_dbhz;
    reflected_ok_[i] = cn0_reflected_[i] >= s.cn0_mask_dbhz;
  }
}

CellPrediction EpochModel::predict(const SignalClass* cls, const float* extra_m, std::size_t stride,
                                   Scratch& scratch, SatelliteOutcome* outcomes) const {
  const std::size_t n = weight_.size();
  scratch.used.resize(n);
  scratch.error.resize(n);
  std::uint8_t* used = scratch.used.data();
  double* error = scratch.error.data();
  for (std::size_t s = 0; s < n; ++s) {
    const SignalClass c = cls[s * stride];
    const bool nlos = c == SignalClass::NLOS;
    switch (c) {
      case SignalClass::MULTIPATH:
        error[s] = envelope_.error_m(extra_m[s * stride]);
        break;
      case SignalClass::NLOS:
        error[s] = extra_m[s * stride];
        break;
      default:
        error[s] = 0.0;
    }
    used[s] = c != SignalClass::BLOCKED && above_mask_[s] &&
              (nlos ? reflected_ok_[s] && !settings_.exclude_nlos : direct_ok_[s]);
    if (!outcomes) continue;
    SatelliteOutcome& o = outcomes[s];
    o.error_m = error[s];
    o.cn0_dbhz = nlos ? cn0_reflected_[s] : cn0_direct_[s];
    o.reason = c == SignalClass::BLOCKED                    ? "blocked"
               : !above_mask_[s]                            ? "below mask"
               : nlos && settings_.exclude_nlos             ? "nlos excluded"
               : !(nlos ? reflected_ok_[s] : direct_ok_[s]) ? "below C/N0 mask"
                                                            : "";
  }
  CellPrediction out;
  receiver::LinearFix f;
  if (settings_.signals == SignalTreatment::Raim) {
    const receiver::RaimFix r =
        receiver::raim_fix(fixer_, used, weight_.data(), error, settings_.raim());
    f = r.fix;
    out.raim_excluded = r.excluded;
    out.raim_alarm = r.alarm;
  } else {
    f = fixer_.solve(used, weight_.data(), error);
  }
  if (outcomes) {
    for (std::size_t s = 0; s < n; ++s) {
      SatelliteOutcome& o = outcomes[s];
      o.used = used[s] != 0;
      o.weight = o.used ? weight_[s] : 0.0;
      if (!o.used && !*o.reason) o.reason = "excluded by RAIM";
    }
  }
  out.n_used = f.n_used;
  out.hdop = f.hdop;
  out.pdop = f.pdop;
  out.error_enu = f.error_enu;
  out.fix_error_h_m = f.error_h_m;
  if (!f.ok) {
    out.reason = f.n_used < f.states ? std::to_string(f.n_used) + " satellites for " +
                                           std::to_string(f.states) + " unknowns"
                                     : "singular geometry";
    return out;
  }
  if (settings_.max_pdop > 0 && !(f.pdop <= settings_.max_pdop)) {
    out.reason = "PDOP above the receiver's mask of " + std::to_string(settings_.max_pdop);
    return out;
  }
  out.fix = true;
  // The open-sky floor adds in quadrature (0 for the paper's receiver).
  out.error_h_m = receiver::with_error_floor(f.error_h_m, settings_.error_floor_m);
  return out;
}

}  // namespace canyon::predict
