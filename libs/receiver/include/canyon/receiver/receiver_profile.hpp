#pragma once
// Named receiver profiles (correlator, front end, attenuation, mask, open-sky error floor and
// how the receiver treats suspect signals), read from TOML. The built-in set is
// datasets/receiver_profiles.toml, compiled in. Format: schemas/receiver_profiles.md.

#include <string>
#include <vector>

#include "canyon/receiver/envelope.hpp"

namespace canyon::receiver {

enum class SignalTreatment {
  UseAll,   // every received signal above the mask (the paper)
  Cn0Mask,  // drop signals whose modelled C/N0 is below a mask (weak reflected-only signals)
  Raim,     // residual test; exclude the worst outlier while the fix fails it
};
SignalTreatment signal_treatment_from_string(const std::string& name);  // use_all|cn0|raim
const char* to_string(SignalTreatment t);

// C/N0 of a received signal:
//   zenith_dbhz - horizon_loss_db (1 - sin el) - 20 log10(range / 20,200 km)
//   - attenuation_db (reflection-only signals, NLOS)
// i.e. the open-sky zenith value, an antenna pattern falling linearly in (1 - sin el) to
// `horizon_loss_db` at the horizon, free-space loss relative to a GPS satellite at zenith, and
// the reflection loss. A MULTIPATH signal is tracked on its direct component: no reflection loss.
struct Cn0Model {
  double zenith_dbhz = 45;
  double horizon_loss_db = 10;
  double mask_dbhz = 0;  // signals below are not used
};
double signal_cn0_dbhz(const Cn0Model& model, double elevation_rad, double range_m,
                       bool reflection_only, double attenuation_db);

struct RaimOptions {
  double sigma_m = 3.0;       // 1-sigma pseudorange error of a healthy signal
  double false_alarm = 1e-3;  // probability the test fails on healthy signals
};

struct ReceiverProfile {
  std::string name, description;
  ReceiverConfig correlator;
  double mask_deg = 10;
  double error_floor_m = 0;  // open-sky horizontal error, combined by root-sum-square
  SignalTreatment signals = SignalTreatment::UseAll;
  Cn0Model cn0;
  RaimOptions raim;
};

// Throws std::invalid_argument naming `source`, the profile and the key (with the line).
std::vector<ReceiverProfile> read_profiles(const std::string& toml_text, const std::string& source);
// The built-in profiles (paper, ublox-m8t, smartphone).
const std::vector<ReceiverProfile>& builtin_profiles();
// Throws std::invalid_argument listing the known names.
const ReceiverProfile& find_profile(const std::vector<ReceiverProfile>& profiles,
                                    const std::string& name);

// The predicted (multipath/NLOS) horizontal error combined with the open-sky floor:
// sqrt(e^2 + floor^2). Independent error sources add in quadrature; with floor 0 it is e.
double with_error_floor(double error_m, double floor_m);

// The x with P(chi2_dof > x) = p, from the regularised incomplete gamma function (to ~1e-12).
double chi2_threshold(double p, int dof);

}  // namespace canyon::receiver
