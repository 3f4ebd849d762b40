#pragma once
// One receiver configuration: every setting of the modelled receiver, typed, with one table of
// fields (name, flag, range or choices) that every source is parsed and range-checked against:
// map jobs' [receiver] tables, receiver-profile files and command-line flags. A profile gives
// defaults, a job's keys or a command's flags override them (resolve_settings()).
//
// The unit fingerprint of the map stage digests every field through the same table
// (add_to_digest), so a new field cannot be left out of it: a test enumerates the struct's
// members and fails if the table misses one.

#include <functional>
#include <string>
#include <variant>
#include <vector>

#include "canyon/receiver/envelope.hpp"
#include "canyon/receiver/position_fix.hpp"

namespace canyon {
class Sha256;
}

namespace canyon::receiver {

enum class SignalTreatment {
  UseAll,   // every received signal above the mask (the paper)
  Cn0Mask,  // drop signals whose modelled C/N0 is below a mask (weak reflected-only signals)
  Raim,     // residual test; exclude the worst outlier while the fix fails it
};
SignalTreatment signal_treatment_from_string(const std::string& name);  // use_all|cn0|raim
const char* to_string(SignalTreatment t);
const char* to_string(EnvelopeBound b);  // inphase | outphase

// Where a signal's C/N0 comes from.
enum class Cn0Source {
  Simple,      // zenith value, linear antenna loss to the horizon (Cn0Model below)
  LinkBudget,  // ICD power, free-space loss, antenna pattern, noise (link_budget.hpp)
};
// Which multipath error a reflection beside its direct signal gives.
enum class MultipathPhase {
  Bound,    // envelope_bound's side of the envelope at every epoch (the paper: the upper bound)
  Carrier,  // at the reflection's relative carrier phase: theta = pi - 2 pi extra / lambda, so
            // the coherent DLL sees a = alpha cos theta, which turns over every half wavelength
            // of extra path (a wall 20 m away: ~0.35 m of extra path a minute as a satellite
            // rises 0.5 deg): each epoch's error lies between the out-of-phase and the in-phase
            // envelope, as a receiver's does
};
// Which part of a signal with data and pilot components the receiver's C/N0 (and so its
// tracking threshold and C/N0 weights) measures.
enum class Cn0Component {
  Total,  // data + pilot (a receiver combining both, or a signal with one component)
  Pilot,  // the pilot alone (a receiver reporting the pilot channel: RINEX codes 1C for
          // Galileo E1, 5Q/7Q for E5a/E5b, 1P for B1C, 5Q for L5): the ICD's share of the power
};
// How much of a signal a wall's reflection keeps.
enum class ReflectionModel {
  Fixed,    // attenuation_db below the direct signal, for every wall and angle (the paper)
  Fresnel,  // the wall material's Fresnel coefficients at the incidence angle, RHCP -> LHCP,
            // the antenna's co- and cross-polar gains (link_budget.hpp)
};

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

// Flat on purpose (scalars and enums only): the field table covers each member, and a test
// counts the members.
struct ReceiverSettings {
  // Correlator and front end: the multipath error envelope.
  Correlator correlator = Correlator::Strobe;
  double spacing_chips = 0.2;
  double attenuation_db = 6.0;  // reflection power below the direct signal
  double bandwidth_mhz = 0.0;   // two-sided; 0 = infinite
  EnvelopeBound envelope_bound = EnvelopeBound::InPhase;
  MultipathPhase multipath_phase = MultipathPhase::Bound;
  // Which signals are used, and how they are weighted.
  double mask_deg = 10.0;
  SignalTreatment signals = SignalTreatment::UseAll;
  bool exclude_nlos = false;       // drop NLOS signals whatever their C/N0
  bool elevation_weights = false;  // weights sin^2(el); else 1 (the paper)
  double cn0_zenith_dbhz = 45, cn0_horizon_loss_db = 10, cn0_mask_dbhz = 0;
  double raim_sigma_m = 3, raim_false_alarm = 1e-3;
  // The fix.
  ClockMode clock_mode = ClockMode::Estimated;
  // Receivers withhold fixes of poor geometry (u-blox M8: PDOP mask 25 by default); such
  // epochs count as no fix. 0 = report every fix.
  double max_pdop = 25.0;
  double error_floor_m = 0;  // open-sky horizontal error, root-sum-square with the prediction
  // Signals (signal.hpp): each system's own signal, or the GPS C/A envelope for all (the
  // paper); L5-band signals where the satellite has one.
  bool per_signal = false;
  bool dual_frequency = false;
  double bandwidth_l5_mhz = 0.0;  // two-sided, L5/E5a front end; 0 = infinite
  // BOC signals (E1, B1C) need a spacing narrower than their main peak (zeros at 1/3 chip).
  double spacing_boc_chips = 0.2;
  // Link budget (link_budget.hpp).
  Cn0Source cn0_model = Cn0Source::Simple;
  int antenna = 1;  // index into builtin_antennas(): geodetic, patch, phone
  double noise_figure_db = 2.0;
  double antenna_noise_k = 130.0;  // antenna temperature: half sky (~10 K), half ground (~290 K)
  double implementation_loss_db = 1.5;
  Cn0Component cn0_component = Cn0Component::Total;
  double tracking_threshold_dbhz = 0;  // signals below are lost; 0 = none
  // Reflections.
  ReflectionModel reflection_model = ReflectionModel::Fixed;
  int wall_material = 0;  // index into materials(): concrete, brick, glass, wood, metal
  // RMS height of the facade's relief (windows, ledges, balconies) [m]: the specular part of a
  // reflection keeps exp(-8 (pi h sin g / lambda)^2) of its amplitude (Rayleigh roughness).
  double wall_roughness_m = 0;
  // Signals of blocked satellites diffracted over roof edges (ITU-R P.526 knife edges, Deygout
  // construction; raytrace/diffraction.hpp): tracked where stronger than the tracking threshold
  // and than the reflection, with the path's excess length as their error.
  bool diffraction = false;
  // Signals of blocked satellites passed on by two walls in turn (raytrace/double_reflection.hpp)
  // where no single reflection reaches the receiver: NLOS with the double path's excess length
  // and the two bounces' Fresnel loss.
  bool double_reflection = false;
  // Weights 1 / sigma^2, sigma^2 = DLL thermal noise at the signal's C/N0 + (sigma_ure / sin el)^2.
  bool cn0_weights = false;
  double dll_bandwidth_hz = 1.0;
  double coherent_ms = 20.0;
  double sigma_ure_m = 0.0;
  // Constellations the receiver uses (u-blox M8: at most three at once, chosen by configuration).
  bool use_gps = true, use_glonass = true, use_galileo = true, use_beidou = true, use_qzss = true;
  // NavIC and SBAS ranging: chipsets without them (most phones, u-blox M8) do not use them.
  bool use_navic = true, use_sbas = true;
  // BeiDou's GEO satellites (C01-C05, C59-C63: the D2 navigation message): receivers that do
  // not decode D2 never track them (u-blox F9 firmware of 2020, for one).
  bool use_beidou_geo = true;

  bool uses_system(char rinex_letter) const;  // by RINEX letter; any other letter: used
  // The system and, for BeiDou, whether a GEO satellite is used (use_beidou_geo).
  bool uses_satellite(char rinex_letter, int prn) const;

  ReceiverConfig correlator_config() const;
  Cn0Model cn0() const { return {cn0_zenith_dbhz, cn0_horizon_loss_db, cn0_mask_dbhz}; }
  RaimOptions raim() const { return {raim_sigma_m, raim_false_alarm}; }
};

// One setting: its key in TOML (jobs and profiles), its command-line flag, and what it accepts.
struct SettingField {
  enum class Kind { Number, Choice, Switch };
  std::string key;   // e.g. spacing_chips
  std::string flag;  // e.g. --spacing; empty: no flag
  std::string help;
  Kind kind = Kind::Number;
  double lo = 0, hi = 0;             // Number: accepted range
  bool lo_open = false;              // Number: lo itself excluded
  std::vector<std::string> choices;  // Choice: names; the value is the index
  bool envelope = false;  // part of the correlator/front-end group (canyon envelope's flags)
  // False for a field added after stores were made that the map refuses at other values: at
  // its default it is left out of the fingerprint, so older stores' units stay reusable.
  bool fingerprinted_at_default = true;
  // The value as a number (Choice: the index; Switch: 0 or 1), and its setter.
  std::function<double(const ReceiverSettings&)> get;
  std::function<void(ReceiverSettings&, double)> set;

  std::string range_text() const;  // "in [0.01, 1]", "one of el, strobe", "true or false"
  std::string value_text(const ReceiverSettings& s) const;  // as it would be written in TOML
};
const std::vector<SettingField>& receiver_fields();
const SettingField* find_field(const std::string& key);
const SettingField* find_field_by_flag(const std::string& flag);

// A value given for a setting: from TOML a number, a boolean or a string; from the command
// line always text (parsed by the field's kind).
struct SettingValue {
  std::string key;
  std::variant<double, bool, std::string> value;
  long line = 0;  // where it was written (0 = not tied to a line)
  bool from_text = false;
};

// Applies `values` to `settings` in order. Throws InputError(file, value.line,
// label(key) + ": problem") for an unknown key, a wrong type or a value out of range.
void apply_settings(ReceiverSettings& settings, const std::vector<SettingValue>& values,
                    const std::string& file,
                    const std::function<std::string(const std::string& key)>& label);

// Every field, by its key and value, into a digest (the map stage's unit fingerprint).
void add_to_digest(Sha256& digest, const ReceiverSettings& settings);

// Named receiver profiles (datasets/receiver_profiles.toml is the built-in set, compiled in;
// format: schemas/receiver_profiles.md). A profile sets any of the fields above.
struct ReceiverProfile {
  std::string name, description;
  // The receiver's pseudorange error model for integrity (`error_model = "FILE.toml"`, from
  // `canyon errormodel fit`), resolved against the profiles file's folder; "" for none.
  std::string error_model;
  ReceiverSettings settings;
};

// Throws InputError naming `source`, the line, the profile and the key.
std::vector<ReceiverProfile> read_profiles(const std::string& toml_text, const std::string& source);
// Reads a profiles file; throws InputError naming it.
std::vector<ReceiverProfile> read_profiles_file(const std::string& path);
const std::vector<ReceiverProfile>& builtin_profiles();  // paper, ublox-m8t, smartphone
// Throws std::invalid_argument listing the known names.
const ReceiverProfile& find_profile(const std::vector<ReceiverProfile>& profiles,
                                    const std::string& name);

// The settings of `profile` (empty: the defaults, i.e. the paper's receiver) from the built-in
// set or `profiles` when given, with `overrides` applied on top. Throws what find_profile and
// apply_settings throw.
ReceiverSettings resolve_settings(const std::string& profile,
                                  const std::vector<ReceiverProfile>* profiles,
                                  const std::vector<SettingValue>& overrides,
                                  const std::string& file,
                                  const std::function<std::string(const std::string&)>& label);

// The predicted (multipath/NLOS) horizontal error combined with the open-sky floor:
// sqrt(e^2 + floor^2). Independent error sources add in quadrature; with floor 0 it is e.
double with_error_floor(double error_m, double floor_m);

}  // namespace canyon::receiver
