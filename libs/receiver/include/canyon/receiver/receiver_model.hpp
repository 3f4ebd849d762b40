#pragma once
// The modelled receiver, built once from its settings: which signal each satellite is tracked
// on, the code-multipath envelope of each of those signals, the C/N0 of a direct signal, the
// power a wall's reflection keeps, and the pseudorange variance a receiver would weight by.
// The map builds one per run, the probe one per site. Immutable after construction:
// thread-safe.
//
// With the fixed reflection model an envelope is tabulated per signal at attenuation_db (the
// paper's receiver: one envelope, GPS C/A). With the Fresnel model the attenuation differs per
// wall and angle, and with the carrier phase the amplitude the DLL sees differs per epoch:
// envelopes are tabulated at 1, 2, ..., 40 dB and interpolated linearly in dB;
// a reflection keeping more than -1 dB is taken at 1 dB (no real wall reflects all of a signal:
// roughness, finite size), one weaker than 40 dB scales the 40 dB envelope by its amplitude
// (the envelope is proportional to the amplitude ratio for small ratios).

#include <array>
#include <memory>
#include <utility>
#include <vector>

#include "canyon/receiver/envelope.hpp"
#include "canyon/receiver/link_budget.hpp"
#include "canyon/receiver/receiver_settings.hpp"

namespace canyon::receiver {

class ReceiverModel {
 public:
  explicit ReceiverModel(const ReceiverSettings& settings);
  ~ReceiverModel();
  const ReceiverSettings& settings() const { return settings_; }

  Signal signal_for(char system, int prn) const {
    return tracked_signal(system, prn, settings_.per_signal, settings_.dual_frequency);
  }

  // The envelope of `s` at the fixed attenuation (settings.attenuation_db).
  const MultipathEnvelope& envelope(Signal s) const;

  // C/N0 [dB-Hz] of the direct signal of a satellite at `elevation_rad` and `range_m`.
  double direct_cn0_dbhz(char system, Signal s, double elevation_rad, double range_m) const;

  // Power of a reflection below its direct signal at the antenna output [dB]: attenuation_db
  // (fixed model), or from the wall's Fresnel coefficients at grazing-angle sine `sin_grazing`
  // and the antenna's co-/cross-polar gains at `elevation_rad`.
  double reflection_loss_db(Signal s, double elevation_rad, double sin_grazing) const;
  // The same with the antenna's LHCP/RHCP gain ratio at the elevation given (linear:
  // cross_polar_ratio(elevation_rad)), for callers that evaluate many walls per satellite.
  double reflection_loss_db_at(Signal s, double lhcp_to_rhcp, double sin_grazing) const;
  // Two reflections in turn (a double reflection: raytrace/double_reflection.hpp), at grazing
  // sines `sin_first` (the wall the signal meets first) and `sin_second`: each bounce splits
  // the power between the two circular hands by its Fresnel coefficients, and the powers are
  // added without their phases (the two hands' paths differ by centimetres of facade). Fixed
  // model: twice attenuation_db.
  double double_reflection_loss_db_at(Signal s, double lhcp_to_rhcp, double sin_first,
                                      double sin_second) const;
  double cross_polar_ratio(double elevation_rad) const;
  bool fresnel() const { return settings_.reflection_model == ReflectionModel::Fresnel; }
  bool carrier_phase() const { return settings_.multipath_phase == MultipathPhase::Carrier; }
  // Whether a reflection's multipath error needs multipath_error_m (its power or its phase
  // matter) rather than the one fixed envelope.
  bool per_reflection() const { return fresnel() || carrier_phase(); }

  // Code error [m] of a direct signal plus a reflection `loss_db` weaker and `extra_m` longer:
  // on envelope_bound's side of the envelope, or (multipath_phase = carrier) at the
  // reflection's relative carrier phase theta = pi - 2 pi extra / lambda (the reflection's sign
  // change and its delay), i.e. the envelope of amplitude alpha |cos theta| on the side of the
  // sign of cos theta (coherent DLL: a = alpha cos theta). The phase of a real wall's
  // reflection coefficient differs from pi by tens of degrees, but the error's distribution over
  // epochs does not depend on it: the extra path changes by wavelengths within minutes.
  double multipath_error_m(Signal s, double extra_m, double loss_db) const;

  // Pseudorange variance [m^2] of a signal tracked at `cn0_dbhz` from `elevation_rad`: the
  // early-minus-late DLL's thermal noise (Kaplan & Hegarty, 2nd ed., eq. 5.87, BPSK form; for
  // BOC signals an upper bound) at the settings' spacing, loop bandwidth and integration time,
  // in the signal's chips, plus (sigma_ure / sin el)^2.
  double pseudorange_variance_m2(Signal s, double cn0_dbhz, double elevation_rad) const;
  // The DLL thermal noise alone [m, one sigma] (the first term of pseudorange_variance_m2).
  double dll_noise_m(Signal s, double cn0_dbhz) const;

  // Whether a signal tracked at `cn0_dbhz` is used: above the tracking threshold, and above the
  // C/N0 mask when the signals are screened by it.
  bool usable(double cn0_dbhz) const;

 private:
  ReceiverSettings settings_;
  const AntennaPattern* antenna_;
  double noise_dbw_hz_ = 0;
  std::array<std::unique_ptr<MultipathEnvelope>, kSignals> fixed_;
  std::array<std::vector<MultipathEnvelope>, kSignals> levels_;  // per reflection: 1..40 dB
  std::array<double, kSignals> wavelength_m_{};
  std::array<std::vector<double>, kSignals> co_, cross_;  // Fresnel: vs sin grazing
  // co_ and cross_ of signal s at a grazing sine (interpolated).
  std::pair<double, double> fresnel_powers(Signal s, double sin_grazing) const;
};

}  // namespace canyon::receiver
