#include "canyon/receiver/receiver_settings.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "canyon/core/digest.hpp"
#include "canyon/core/error.hpp"
#include "canyon/core/numbers.hpp"
#include "canyon/geo/constellation.hpp"
#include "canyon/receiver/link_budget.hpp"

namespace canyon::receiver {

namespace {
// Indexed by SignalTreatment (the names jobs and profiles use).
constexpr const char* kTreatments[] = {"use_all", "cn0", "raim"};
}  // namespace

SignalTreatment signal_treatment_from_string(const std::string& name) {
  for (int k = 0; k < 3; ++k)
    if (name == kTreatments[k]) return static_cast<SignalTreatment>(k);
  throw std::invalid_argument("unknown signal treatment '" + name +
                              "' (expected use_all, cn0 or raim)");
}

const char* to_string(SignalTreatment t) {
  return kTreatments[static_cast<int>(t)];
}

const char* to_string(EnvelopeBound b) {
  return b == EnvelopeBound::InPhase ? "inphase" : "outphase";
}

double signal_cn0_dbhz(const Cn0Model& m, double el, double range_m, bool reflection_only,
                       double attenuation_db) {
  constexpr double kZenithRangeM = 20.2e6;  // GPS orbit altitude: range at zenith
  return m.zenith_dbhz - m.horizon_loss_db * (1.0 - std::sin(std::max(0.0, el))) -
         20.0 * std::log10(range_m / kZenithRangeM) - (reflection_only ? attenuation_db : 0.0);
}

double with_error_floor(double error_m, double floor_m) {
  return std::hypot(error_m, floor_m);
}

bool ReceiverSettings::uses_system(char letter) const {
  switch (letter) {
    case 'G':
      return use_gps;
    case 'R':
      return use_glonass;
    case 'E':
      return use_galileo;
    case 'C':
      return use_beidou;
    case 'J':
      return use_qzss;
    case 'I':
      return use_navic;
    case 'S':
      return use_sbas;
    default:
      return true;
  }
}

bool ReceiverSettings::uses_satellite(char letter, int prn) const {
  if (!uses_system(letter)) return false;
  return letter != 'C' || use_beidou_geo || !geo::is_beidou_geo_prn(prn);
}

ReceiverConfig ReceiverSettings::correlator_config() const {
  ReceiverConfig c;
  c.correlator = correlator;
  c.spacing_chips = spacing_chips;
  c.attenuation_db = attenuation_db;
  c.bandwidth_mhz = bandwidth_mhz;
  c.bound = envelope_bound;
  c.signal = Signal::L1CA;
  return c;
}

namespace {

using Kind = SettingField::Kind;

SettingField number(const char* key, const char* flag, double ReceiverSettings::*m, double lo,
                    double hi, const char* help, bool envelope = false, bool lo_open = false) {
  SettingField f;
  f.key = key;
  f.flag = flag;
  f.help = help;
  f.kind = Kind::Number;
  f.lo = lo;
  f.hi = hi;
  f.lo_open = lo_open;
  f.envelope = envelope;
  f.get = [m](const ReceiverSettings& s) { return s.*m; };
  f.set = [m](ReceiverSettings& s, double v) { s.*m = v; };
  return f;
}

template <class E>
SettingField choice(const char* key, const char* flag, E ReceiverSettings::*m,
                    std::vector<std::string> names, const char* help, bool envelope = false) {
  SettingField f;
  f.key = key;
  f.flag = flag;
  f.help = help;
  f.kind = Kind::Choice;
  f.choices = std::move(names);
  f.envelope = envelope;
  f.get = [m](const ReceiverSettings& s) { return static_cast<double>(static_cast<int>(s.*m)); };
  f.set = [m](ReceiverSettings& s, double v) { s.*m = static_cast<E>(static_cast<int>(v)); };
  return f;
}

SettingField toggle(const char* key, const char* flag, bool ReceiverSettings::*m,
                    const char* help) {
  SettingField f;
  f.key = key;
  f.flag = flag;
  f.help = help;
  f.kind = Kind::Switch;
  f.get = [m](const ReceiverSettings& s) { return s.*m ? 1.0 : 0.0; };
  f.set = [m](ReceiverSettings& s, double v) { s.*m = v != 0; };
  return f;
}

// A field added after stores were made, which the map refuses at any other value than its
// default: at the default it is left out of the fingerprint (add_to_digest), so a re-run of an
// older store reuses its units; any other value still changes the digest.
SettingField added_later(SettingField f) {
  f.fingerprinted_at_default = false;
  return f;
}

std::string shortest(double v) {
  return format_g(v, 15);
}

}  // namespace

std::string SettingField::range_text() const {
  switch (kind) {
    case Kind::Number:
      return std::string("in ") + (lo_open ? "(" : "[") + shortest(lo) + ", " + shortest(hi) + "]";
    case Kind::Choice: {
      std::string out = "one of ";
      for (std::size_t i = 0; i < choices.size(); ++i) out += (i ? ", " : "") + choices[i];
      return out;
    }
    case Kind::Switch:
      return "true or false";
  }
  return "";
}

std::string SettingField::value_text(const ReceiverSettings& s) const {
  const double v = get(s);
  switch (kind) {
    case Kind::Number:
      return shortest(v);
    case Kind::Choice:
      return "\"" + choices[static_cast<std::size_t>(v)] + "\"";
    case Kind::Switch:
      return v != 0 ? "true" : "false";
  }
  return "";
}

const std::vector<SettingField>& receiver_fields() {
  using S = ReceiverSettings;
  static const std::vector<SettingField> fields = {
      choice("correlator", "--correlator", &S::correlator, {"el", "strobe"},
             "DLL discriminator: el (early-minus-late) or strobe (double delta, d and 2d)", true),
      number("spacing_chips", "--spacing", &S::spacing_chips, 0.01, 1.0,
             "Correlator spacing d [chips] (strobe: d and 2d)", true),
      number("attenuation_db", "--attenuation-db", &S::attenuation_db, 0.0, 60.0,
             "Reflection power below the direct signal [dB] (6 dB: amplitude 0.501)", true),
      number("bandwidth_mhz", "--bandwidth-mhz", &S::bandwidth_mhz, 0.0, 1000.0,
             "Two-sided front-end bandwidth [MHz]; 0 = infinite", true),
      choice("envelope_bound", "--envelope-bound", &S::envelope_bound, {"inphase", "outphase"},
             "Envelope used for errors: inphase (upper bound) or outphase", true),
      choice("multipath_phase", "--multipath-phase", &S::multipath_phase, {"bound", "carrier"},
             "Multipath error at each epoch: bound (envelope_bound's envelope) or carrier (at the "
             "reflection's carrier phase, pi - 2 pi extra / lambda: between the two envelopes)"),
      number("mask_deg", "--mask", &S::mask_deg, 0.0, 89.0,
             "Receiver elevation mask [deg]: lower satellites are not used"),
      choice("signals", "--signals", &S::signals, {"use_all", "cn0", "raim"},
             "Treatment of suspect signals: use_all, cn0 (C/N0 mask) or raim"),
      toggle("exclude_nlos", "--exclude-nlos", &S::exclude_nlos,
             "Do not use NLOS signals (as a receiver rejecting every reflection-only signal)"),
      toggle("elevation_weights", "--elevation-weights", &S::elevation_weights,
             "Weight pseudoranges by sin^2(elevation)"),
      number("cn0_zenith_dbhz", "--cn0-zenith-dbhz", &S::cn0_zenith_dbhz, 0.0, 80.0,
             "Open-sky C/N0 at zenith [dB-Hz]"),
      number("cn0_horizon_loss_db", "--cn0-horizon-loss-db", &S::cn0_horizon_loss_db, 0.0, 40.0,
             "Antenna gain loss at the horizon relative to zenith [dB]"),
      number("cn0_mask_dbhz", "--cn0-mask-dbhz", &S::cn0_mask_dbhz, 0.0, 80.0,
             "Signals with a lower modelled C/N0 are not used (signals = cn0) [dB-Hz]"),
      number("raim_sigma_m", "--raim-sigma-m", &S::raim_sigma_m, 1e-3, 1000.0,
             "1-sigma pseudorange error of a healthy signal, for the RAIM test [m]"),
      number("raim_false_alarm", "--raim-false-alarm", &S::raim_false_alarm, 1e-12, 0.5,
             "RAIM false-alarm probability"),
      choice("clock_mode", "--clock-mode", &S::clock_mode, {"estimated", "synchronized"},
             "estimated (clock + inter-system biases) or synchronized (position only, as the "
             "paper)"),
      number("max_pdop", "--max-pdop", &S::max_pdop, 0.0, 1000.0,
             "Fixes with a larger PDOP are withheld (no fix); 0 = no PDOP mask"),
      number("error_floor_m", "--error-floor-m", &S::error_floor_m, 0.0, 1000.0,
             "Open-sky horizontal error [m], root-sum-square with the predicted error"),
      toggle("per_signal", "--per-signal", &S::per_signal,
             "Each system on its own signal (L1 C/A, E1 CBOC, B1I, GLONASS L1OF); false: the GPS "
             "C/A envelope for every system"),
      toggle("dual_frequency", "--dual-frequency", &S::dual_frequency,
             "Track L5 / E5a / B2a (BPSK(10)) where the satellite has it (per_signal)"),
      number("spacing_boc_chips", "--spacing-boc", &S::spacing_boc_chips, 0.01, 0.3,
             "Correlator spacing for BOC signals (E1, B1C) [chips] (per_signal)", true),
      number("bandwidth_l5_mhz", "--bandwidth-l5-mhz", &S::bandwidth_l5_mhz, 0.0, 1000.0,
             "Two-sided L5/E5a front-end bandwidth [MHz]; 0 = infinite", true),
      choice("cn0_model", "--cn0-model", &S::cn0_model, {"simple", "link_budget"},
             "C/N0 source: simple (zenith value and horizon loss) or link_budget (ICD power, "
             "free-space loss, antenna pattern, noise)"),
      choice("antenna", "--antenna", &S::antenna, builtin_antenna_names(),
             "Receive-antenna gain pattern (datasets/antenna_patterns.toml)"),
      number("noise_figure_db", "--noise-figure-db", &S::noise_figure_db, 0.0, 20.0,
             "Receiver noise figure [dB] (link_budget)"),
      number("antenna_noise_k", "--antenna-noise-k", &S::antenna_noise_k, 0.0, 1000.0,
             "Antenna noise temperature [K] (link_budget)"),
      number("implementation_loss_db", "--implementation-loss-db", &S::implementation_loss_db, 0.0,
             20.0, "Correlation, quantisation and filtering losses [dB] (link_budget)"),
      choice("cn0_component", "--cn0-component", &S::cn0_component, {"total", "pilot"},
             "Power the C/N0 counts for data + pilot signals (E1, B1C, L5, E5a, B2a): total or "
             "the pilot's ICD share (link_budget)"),
      number("tracking_threshold_dbhz", "--tracking-threshold-dbhz", &S::tracking_threshold_dbhz,
             0.0, 80.0, "Signals with a lower C/N0 are not tracked [dB-Hz]; 0 = none"),
      choice("reflection_model", "--reflection-model", &S::reflection_model, {"fixed", "fresnel"},
             "Reflection power: fixed (attenuation_db) or fresnel (wall material, incidence "
             "angle, polarisation, antenna)"),
      choice("wall_material", "--wall-material", &S::wall_material, material_names(),
             "Wall material for the Fresnel coefficients (ITU-R P.2040-3)"),
      number("wall_roughness_m", "--wall-roughness-m", &S::wall_roughness_m, 0.0, 1.0,
             "RMS facade relief [m]: specular reflections lose exp(-8 (pi h sin g / lambda)^2) "
             "of their amplitude (fresnel); 0 = smooth walls"),
      toggle("diffraction", "--diffraction", &S::diffraction,
             "Track signals of blocked satellites diffracted over roof edges (ITU-R P.526 knife "
             "edges, Deygout), where stronger than the reflection"),
      added_later(toggle("double_reflection", "--double-reflection", &S::double_reflection,
                         "Trace second-order reflections (two walls in turn) for blocked "
                         "satellites that no single reflection reaches: NLOS with the double "
                         "path's excess")),
      toggle("cn0_weights", "--cn0-weights", &S::cn0_weights,
             "Weight pseudoranges by 1/sigma^2 from the DLL noise at the C/N0 and sigma_ure / sin "
             "el"),
      number("dll_bandwidth_hz", "--dll-bandwidth-hz", &S::dll_bandwidth_hz, 0.01, 100.0,
             "Code loop noise bandwidth [Hz] (cn0_weights)"),
      number("coherent_ms", "--coherent-ms", &S::coherent_ms, 0.5, 1000.0,
             "Coherent integration time [ms] (cn0_weights)"),
      toggle("use_gps", "--use-gps", &S::use_gps, "Use GPS satellites"),
      toggle("use_glonass", "--use-glonass", &S::use_glonass, "Use GLONASS satellites"),
      toggle("use_galileo", "--use-galileo", &S::use_galileo, "Use Galileo satellites"),
      toggle("use_beidou", "--use-beidou", &S::use_beidou, "Use BeiDou satellites"),
      toggle("use_beidou_geo", "--use-beidou-geo", &S::use_beidou_geo,
             "Track BeiDou GEO satellites (C01-C05, C59-C63; D2 navigation message)"),
      toggle("use_qzss", "--use-qzss", &S::use_qzss, "Use QZSS satellites"),
      toggle("use_navic", "--use-navic", &S::use_navic, "Use NavIC (IRNSS) satellites"),
      toggle("use_sbas", "--use-sbas", &S::use_sbas,
             "Range on SBAS satellites (their broadcast positions)"),
      number("sigma_ure_m", "--sigma-ure-m", &S::sigma_ure_m, 0.0, 100.0,
             "Zenith range error besides the DLL noise [m], scaled by 1 / sin el (cn0_weights)"),
  };
  return fields;
}

const SettingField* find_field(const std::string& key) {
  for (const auto& f : receiver_fields())
    if (f.key == key) return &f;
  return nullptr;
}

const SettingField* find_field_by_flag(const std::string& flag) {
  for (const auto& f : receiver_fields())
    if (!f.flag.empty() && f.flag == flag) return &f;
  return nullptr;
}

namespace {

// The value of `v` for field `f`, or throws std::invalid_argument saying what is wrong.
double field_value(const SettingField& f, const SettingValue& v) {
  switch (f.kind) {
    case Kind::Number: {
      double x = 0;
      if (const double* d = std::get_if<double>(&v.value)) {
        x = *d;
      } else if (const std::string* t = std::get_if<std::string>(&v.value);
                 t && v.from_text && parse_double(*t)) {
        x = *parse_double(*t);
      } else {
        throw std::invalid_argument("expected a number");
      }
      const bool ok = std::isfinite(x) && (f.lo_open ? x > f.lo : x >= f.lo) && x <= f.hi;
      if (!ok) throw std::invalid_argument("must be " + f.range_text() + ", not " + shortest(x));
      return x;
    }
    case Kind::Choice: {
      const std::string* t = std::get_if<std::string>(&v.value);
      if (!t) throw std::invalid_argument("expected a string, " + f.range_text());
      for (std::size_t i = 0; i < f.choices.size(); ++i)
        if (*t == f.choices[i]) return static_cast<double>(i);
      throw std::invalid_argument("'" + *t + "': expected " + f.range_text());
    }
    case Kind::Switch: {
      if (const bool* b = std::get_if<bool>(&v.value)) return *b ? 1 : 0;
      const std::string* t = std::get_if<std::string>(&v.value);
      if (t && v.from_text && (*t == "true" || *t == "false")) return *t == "true" ? 1 : 0;
      throw std::invalid_argument("expected true or false");
    }
  }
  return 0;
}

}  // namespace

void apply_settings(ReceiverSettings& s, const std::vector<SettingValue>& values,
                    const std::string& file,
                    const std::function<std::string(const std::string&)>& label) {
  for (const SettingValue& v : values) {
    const SettingField* f = find_field(v.key);
    if (!f) {
      std::string known;
      for (const auto& k : receiver_fields()) known += (known.empty() ? "" : ", ") + k.key;
      throw InputError(file, v.line,
                       label(v.key) + ": unknown key (receiver settings: " + known + ")");
    }
    try {
      f->set(s, field_value(*f, v));
    } catch (const std::invalid_argument& e) {
      throw InputError(file, v.line, label(v.key) + ": " + e.what());
    }
  }
}

void add_to_digest(Sha256& d, const ReceiverSettings& s) {
  static const ReceiverSettings defaults;
  for (const auto& f : receiver_fields()) {
    if (!f.fingerprinted_at_default && f.get(s) == f.get(defaults)) continue;
    d.update_field(f.key).update_double(f.get(s));
  }
}

}  // namespace canyon::receiver
