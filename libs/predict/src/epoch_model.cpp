#include "canyon/predict/epoch_model.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>

#include "canyon/receiver/raim.hpp"

namespace canyon::predict {

using raytrace::SignalClass;
using receiver::SignalTreatment;

namespace {
std::atomic<std::uint64_t> next_serial{1};
}  // namespace

EpochModel::EpochModel(const receiver::ReceiverModel& rx, const EpochSatellites& sats)
    : rx_(rx),
      settings_(rx.settings()),
      serial_(next_serial.fetch_add(1, std::memory_order_relaxed)),
      fixer_(sats.los_enu, sats.systems, rx.settings().clock_mode) {
  const receiver::ReceiverSettings& s = settings_;
  const std::size_t n = sats.los_enu.size();
  const double mask = s.mask_deg * M_PI / 180.0;
  signal_.resize(n);
  los_h_.resize(n);
  elevation_ = sats.elevation_rad;
  weight_.resize(n);
  weight_reflected_.resize(n);
  cross_polar_.resize(n);
  above_mask_.resize(n);
  system_used_.resize(n);
  direct_ok_.resize(n);
  reflected_ok_.resize(n);
  cn0_direct_.resize(n);
  cn0_reflected_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double el = sats.elevation_rad[i];
    const char system = static_cast<char>(sats.systems[i]);
    const int prn = i < sats.prns.size() ? sats.prns[i] : 0;
    signal_[i] = rx.signal_for(system, prn);
    inv_sqrt_lambda_.push_back(1.0 / std::sqrt(receiver::carrier_wavelength_m(signal_[i])));
    los_h_[i] = sats.los_enu[i].head<2>();
    above_mask_[i] = el >= mask;
    system_used_[i] = s.uses_satellite(system, prn);
    const double sin_el = std::sin(el);
    // A MULTIPATH signal is tracked on its direct component; an NLOS one on the reflection
    // (here at the fixed attenuation; the Fresnel model replaces it per wall in predict()).
    cn0_direct_[i] = rx.direct_cn0_dbhz(system, signal_[i], el, sats.range_m[i]);
    cn0_reflected_[i] = cn0_direct_[i] - s.attenuation_db;
    direct_ok_[i] = rx.usable(cn0_direct_[i]);
    reflected_ok_[i] = rx.usable(cn0_reflected_[i]);
    weight_[i] = s.cn0_weights ? 1.0 / rx.pseudorange_variance_m2(signal_[i], cn0_direct_[i], el)
                 : s.elevation_weights ? sin_el * sin_el
                                       : 1.0;
    weight_reflected_[i] = s.cn0_weights
                               ? 1.0 / rx.pseudorange_variance_m2(signal_[i], cn0_reflected_[i], el)
                               : weight_[i];
    cross_polar_[i] = rx.fresnel() ? rx.cross_polar_ratio(el) : 0.0;
  }
}

CellPrediction EpochModel::predict(const CellRays& rays, Scratch& scratch,
                                   SatelliteOutcome* outcomes) const {
  const std::size_t n = weight_.size();
  // Only what the rays' classes decide is remembered: not with code noise or diffraction paths
  // (each cell's own).
  const bool memo =
      !rays.code_noise && !(settings_.diffraction && rays.diffraction) && n <= kPatternSatellites;
  if (!memo) return predict_afresh(rays, scratch, outcomes);
  Scratch::Pattern key{{0, 0}};
  for (std::size_t s = 0; s < n; ++s) {
    const SignalClass c = rays.cls[s * rays.stride];
    if (c == SignalClass::MULTIPATH || c == SignalClass::NLOS)
      return predict_afresh(rays, scratch, outcomes);
    key.blocked[s >> 6] |= static_cast<std::uint64_t>(c == SignalClass::BLOCKED) << (s & 63);
  }
  if (scratch.pattern_model != serial_) {
    scratch.patterns.clear();
    scratch.last_pattern = nullptr;
    scratch.pattern_model = serial_;
  }
  if (!scratch.last_pattern || !(scratch.last_pattern->first == key)) {
    auto it = scratch.patterns.find(key);
    if (it == scratch.patterns.end()) {
      if (scratch.patterns.size() >= kMaxPatterns) return predict_afresh(rays, scratch, outcomes);
      // Each satellite's outcome is kept too (it does not change the prediction), for the
      // callers that ask for it ([integrity]'s protection levels).
      Scratch::PatternPrediction entry;
      entry.outcomes.resize(n);
      entry.prediction = predict_afresh(rays, scratch, entry.outcomes.data());
      it = scratch.patterns.emplace(key, std::move(entry)).first;
    }
    // (References to an unordered_map's elements survive its rehashing.)
    scratch.last_pattern = &*it;
  }
  const Scratch::PatternPrediction& known = scratch.last_pattern->second;
  if (outcomes) std::copy(known.outcomes.begin(), known.outcomes.end(), outcomes);
  return known.prediction;
}

CellPrediction EpochModel::predict_afresh(const CellRays& rays, Scratch& scratch,
                                          SatelliteOutcome* outcomes) const {
  const std::size_t n = weight_.size();
  scratch.used.resize(n);
  scratch.error.resize(n);
  scratch.weight.resize(n);
  std::uint8_t* used = scratch.used.data();
  double* error = scratch.error.data();
  double* weight = scratch.weight.data();
  const bool per_wall = rx_.fresnel() && rays.wall && rays.walls;
  // The reflection's own loss (per wall) or phase (per extra path) sets its multipath error.
  const bool per_reflection = per_wall || rx_.carrier_phase();
  const bool diffract = settings_.diffraction && rays.diffraction;
  const std::size_t stride = rays.stride;
  if (per_wall && (scratch.model != serial_ || scratch.wall_list != rays.walls)) {
    scratch.walls.assign(n, {});
    scratch.model = serial_;
    scratch.wall_list = rays.walls;
  }
  for (std::size_t s = 0; s < n; ++s) {
    const SignalClass c = rays.cls[s * stride];
    const bool nlos_ray = c == SignalClass::NLOS;
    const bool reflection = nlos_ray || c == SignalClass::MULTIPATH;
    double loss = settings_.attenuation_db;
    Scratch::WallMemo* memo = nullptr;  // this satellite's reflecting wall's, with per_wall
    const std::int32_t far = rays.far_wall && nlos_ray ? rays.far_wall[s * stride] : -1;
    if (far >= 0) {
      // A double reflection: the signal meets the far wall at the satellite's own grazing
      // angle, then the near one with its direction mirrored in the far wall. Not memoised
      // (few rays, each its own pair).
      loss = 2.0 * settings_.attenuation_db;
      const std::int32_t w = rays.wall ? rays.wall[s * stride] : -1;
      if (per_wall && w >= 0) {
        const Eigen::Vector2d& n_far = (*rays.walls)[static_cast<std::size_t>(far)].normal;
        const Eigen::Vector2d& n_near = (*rays.walls)[static_cast<std::size_t>(w)].normal;
        const Eigen::Vector2d turned = los_h_[s] - 2.0 * los_h_[s].dot(n_far) * n_far;
        loss = rx_.double_reflection_loss_db_at(signal_[s], cross_polar_[s],
                                                std::abs(los_h_[s].dot(n_far)),
                                                std::abs(turned.dot(n_near)));
      }
    } else if (reflection && per_wall) {
      const std::int32_t w = rays.wall[s * stride];
      if (w >= 0) {
        memo = &scratch.walls[s];
        if (memo->wall != w) {  // another wall than the last cell's: the pair's terms afresh
          const Eigen::Vector2d& normal = (*rays.walls)[static_cast<std::size_t>(w)].normal;
          *memo = {};
          memo->wall = w;
          memo->loss_db = rx_.reflection_loss_db_at(signal_[s], cross_polar_[s],
                                                    std::abs(los_h_[s].dot(normal)));
        }
        loss = memo->loss_db;
      }
    }
    // A signal diffracted over the roof edges (receiver.diffraction) is tracked where it is above
    // the threshold and stronger than the reflection (if any); its error is the path's excess
    // length plus, with a reflection beside it, that reflection's multipath error at their
    // relative delay and power.
    double diffraction_loss = NAN, diffraction_excess = 0;
    if (diffract && (c == SignalClass::BLOCKED || nlos_ray)) {
      const raytrace::DiffractionPath& d = rays.diffraction[s * stride];
      if (d.valid()) {
        double j = 0;
        for (float g : d.v_sqrt_m) {
          if (!std::isnan(g)) j += receiver::knife_edge_loss_db(g * inv_sqrt_lambda_[s]);
        }
        diffraction_loss = j;
        diffraction_excess = d.excess_m;
      }
    }
    const bool diffracted = !std::isnan(diffraction_loss) &&
                            rx_.usable(cn0_direct_[s] - diffraction_loss) &&
                            (!nlos_ray || diffraction_loss < loss);
    const bool nlos = nlos_ray && !diffracted;
    const bool reflected = nlos || c == SignalClass::MULTIPATH;
    switch (c) {
      case SignalClass::MULTIPATH:
        error[s] = per_reflection
                       ? rx_.multipath_error_m(signal_[s], rays.extra_m[s * stride], loss)
                       : rx_.envelope(signal_[s]).error_m(rays.extra_m[s * stride]);
        break;
      case SignalClass::NLOS:
        error[s] = rays.extra_m[s * stride];
        break;
      default:
        error[s] = 0.0;
    }
    double cn0 = cn0_direct_[s];
    bool tracked = direct_ok_[s];
    if (nlos && memo) {
      // Off a known wall: C/N0, tracking and weight are the pair's, computed the first time the
      // pair is NLOS.
      if (!memo->nlos_ready) {
        memo->nlos_ready = true;
        memo->nlos_cn0 = cn0_direct_[s] - loss;
        memo->nlos_tracked = rx_.usable(memo->nlos_cn0);
        memo->nlos_weight =
            settings_.cn0_weights
                ? 1.0 / rx_.pseudorange_variance_m2(signal_[s], memo->nlos_cn0, elevation_[s])
                : weight_reflected_[s];
      }
      cn0 = memo->nlos_cn0;
      tracked = memo->nlos_tracked;
    } else if (nlos) {
      cn0 = per_wall || far >= 0 ? cn0_direct_[s] - loss : cn0_reflected_[s];
      tracked = per_wall || far >= 0 ? rx_.usable(cn0) : reflected_ok_[s];
    }
    if (diffracted) {
      cn0 = cn0_direct_[s] - diffraction_loss;
      tracked = true;
      error[s] = diffraction_excess;
      if (nlos_ray) {
        // The reflection beside it, `loss - diffraction_loss` dB weaker, delayed by
        // the difference of the two excess paths.
        error[s] +=
            per_reflection
                ? rx_.multipath_error_m(signal_[s], rays.extra_m[s * stride] - diffraction_excess,
                                        loss - diffraction_loss)
                : rx_.envelope(signal_[s]).error_m(rays.extra_m[s * stride] - diffraction_excess);
      }
    }
    if (rays.code_noise && tracked)
      error[s] += rays.code_noise[s] * rx_.dll_noise_m(signal_[s], cn0);
    used[s] = (c != SignalClass::BLOCKED || diffracted) && above_mask_[s] && system_used_[s] &&
              tracked && !(nlos && settings_.exclude_nlos);
    // An NLOS signal is weighted at its reflection's C/N0: per wall with the Fresnel model.
    weight[s] = diffracted && settings_.cn0_weights
                    ? 1.0 / rx_.pseudorange_variance_m2(signal_[s], cn0, elevation_[s])
                : !nlos ? weight_[s]
                : memo  ? memo->nlos_weight
                : !(settings_.cn0_weights && (per_wall || far >= 0))
                    ? weight_reflected_[s]
                    : 1.0 / rx_.pseudorange_variance_m2(signal_[s], cn0, elevation_[s]);
    if (!outcomes) continue;
    SatelliteOutcome& o = outcomes[s];
    o.tracked = (c != SignalClass::BLOCKED || diffracted) && tracked;
    o.error_m = error[s];
    o.cn0_dbhz = cn0;
    o.signal = signal_[s];
    o.reflection_loss_db = reflected ? loss : NAN;
    o.diffraction_loss_db = diffracted ? diffraction_loss : NAN;
    o.reason = c == SignalClass::BLOCKED && !diffracted ? "blocked"
               : !system_used_[s]                       ? "system not used"
               : !above_mask_[s]                        ? "below mask"
               : nlos && settings_.exclude_nlos         ? "nlos excluded"
               : !tracked ? (cn0 < settings_.tracking_threshold_dbhz ? "below tracking threshold"
                                                                     : "below C/N0 mask")
                          : "";
  }
  CellPrediction out;
  receiver::LinearFix f;
  if (settings_.signals == SignalTreatment::Raim) {
    const receiver::RaimFix r = receiver::raim_fix(fixer_, used, weight, error, settings_.raim());
    f = r.fix;
    out.raim_excluded = r.excluded;
    out.raim_alarm = r.alarm;
  } else {
    f = fixer_.solve(used, weight, error);
  }
  if (outcomes) {
    for (std::size_t s = 0; s < n; ++s) {
      SatelliteOutcome& o = outcomes[s];
      o.used = used[s] != 0;
      o.weight = o.used ? weight[s] : 0.0;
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
