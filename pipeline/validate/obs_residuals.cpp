#include "obs_residuals.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "canyon/core/percentile.hpp"
#include "canyon/geo/local_frame.hpp"
#include "canyon/gnss/atmosphere.hpp"
#include "canyon/gnss/signal_geometry.hpp"

namespace canyon::validate {
namespace {

using gnss::System;
using receiver::Signal;

constexpr double kC = gnss::kSpeedOfLight;

bool is_inav(int data_source) {
  return (data_source & 0x5) != 0 || data_source == 0;
}

// The carrier of RINEX band `band` of `system` [Hz]; GLONASS at channel `k`.
double band_frequency_hz(System system, char band, int k) {
  switch (system) {
    case System::GLONASS:
      return band == '2' ? gnss::glonass_g2_hz(k) : gnss::glonass_g1_hz(k);
    case System::BeiDou:
      if (band == '1' || band == '2') return gnss::kFreqB1I;  // 3.02 numbers B1I band 1
      if (band == '7') return gnss::kFreqB2I;
      if (band == '5') return gnss::kFreqL5;
      if (band == '6') return gnss::kFreqB3I;
      return gnss::kFreqL1;
    case System::Galileo:
      if (band == '7') return gnss::kFreqE5b;
      if (band == '5') return gnss::kFreqL5;
      if (band == '6') return gnss::kFreqE6;
      return gnss::kFreqL1;
    default:
      if (band == '2') return gnss::kFreqL2;
      if (band == '5') return gnss::kFreqL5;
      return gnss::kFreqL1;
  }
}

// The broadcast group delay [s] of a code's signal relative to the clock's reference.
double group_delay_s(const gnss::Ephemeris* record, System system, const std::string& code) {
  const auto* k = record ? std::get_if<gnss::KeplerEphemeris>(record) : nullptr;
  if (!k || code.size() != 3) return 0;
  const char band = code[1];
  const auto sq = [](double a, double b) { return (a / b) * (a / b); };
  switch (system) {
    case System::GPS:
    case System::QZSS:
      if (band == '1') return k->tgd;
      if (band == '2') return sq(gnss::kFreqL1, gnss::kFreqL2) * k->tgd;
      return 0;  // L5: its ISC is not in the legacy message
    case System::Galileo: {
      const bool inav = is_inav(k->data_source);
      if (band == '1') return inav ? k->tgd2 : k->tgd;
      if (band == '7') return sq(gnss::kFreqL1, gnss::kFreqE5b) * k->tgd2;
      if (band == '5') return sq(gnss::kFreqL1, gnss::kFreqL5) * k->tgd;
      return 0;
    }
    case System::BeiDou:
      if ((band == '2' || band == '1') && (code[2] == 'I' || code[2] == 'Q' || code[2] == 'X'))
        return k->tgd;
      if (band == '7' && (code[2] == 'I' || code[2] == 'Q' || code[2] == 'X')) return k->tgd2;
      return 0;
    default:
      return 0;
  }
}

const gnss::ObsValue* find_code(const gnss::ObsSatellite& s, const std::vector<std::string>& codes,
                                std::string* which) {
  for (const auto& c : codes) {
    if (const auto* v = s.get("C" + c); v && v->value != 0) {
      *which = "C" + c;
      return v;
    }
  }
  return nullptr;
}

int glonass_channel(const gnss::ObsHeader& h, const gnss::SatelliteId& sat,
                    const gnss::Ephemeris* record) {
  if (const auto it = h.glonass_frequency.find(sat.prn); it != h.glonass_frequency.end())
    return it->second;
  if (const auto* g = record ? std::get_if<gnss::GlonassEphemeris>(record) : nullptr)
    return g->frequency_number;
  return 0;
}

}  // namespace

const char* to_string(IonoSource s) {
  switch (s) {
    case IonoSource::DualFrequency:
      return "dual";
    case IonoSource::Klobuchar:
      return "klobuchar";
    case IonoSource::None:
      return "none";
  }
  return "none";
}

const char* to_string(IonoMode m) {
  switch (m) {
    case IonoMode::Auto:
      return "auto";
    case IonoMode::Broadcast:
      return "broadcast";
    case IonoMode::None:
      return "none";
  }
  return "none";
}

IonoMode iono_mode_from_string(const std::string& s) {
  if (s == "auto") return IonoMode::Auto;
  if (s == "broadcast") return IonoMode::Broadcast;
  if (s == "none") return IonoMode::None;
  throw std::invalid_argument("unknown ionosphere mode '" + s + "' (auto, broadcast, none)");
}

std::vector<std::string> primary_codes(Signal s, System system, char beidou_b1i_band) {
  switch (s) {
    case Signal::L1CA:
      return {"1C"};
    case Signal::G1:
      return {"1C"};
    case Signal::E1:
      return {"1C", "1X", "1B"};
    case Signal::B1I:
      return beidou_b1i_band == '1' ? std::vector<std::string>{"1I", "2I"}
                                    : std::vector<std::string>{"2I", "1I"};
    case Signal::B1C:
      return {"1P", "1X", "1D"};
    case Signal::L5:
      if (system == System::BeiDou) return {"5P", "5X", "5D"};
      return {"5Q", "5X", "5I"};
  }
  return {};
}

CodeComponent code_component(System system, const std::string& code) {
  if (code.size() != 3) return CodeComponent::Single;
  const char band = code[1], attribute = code[2];
  const auto of = [&](char data, char pilot, char both) {
    if (attribute == data) return CodeComponent::Data;
    if (attribute == pilot) return CodeComponent::Pilot;
    if (attribute == both) return CodeComponent::Both;
    return CodeComponent::Single;
  };
  switch (system) {
    case System::Galileo:
      if (band == '1') return of('B', 'C', 'X');
      if (band == '5' || band == '7' || band == '8') return of('I', 'Q', 'X');
      return CodeComponent::Single;
    case System::GPS:
    case System::QZSS:
      if (band == '1') return of('S', 'L', 'X');  // L1C; C/A (1C) is a single component
      if (band == '5') return of('I', 'Q', 'X');
      return CodeComponent::Single;
    case System::BeiDou:
      if (band == '1' || band == '5') return of('D', 'P', 'X');
      if (band == '7') return of('D', 'P', 'Z');
      return CodeComponent::Single;
    default:
      return CodeComponent::Single;
  }
}

const char* to_string(CodeComponent c) {
  switch (c) {
    case CodeComponent::Data:
      return "data";
    case CodeComponent::Pilot:
      return "pilot";
    case CodeComponent::Both:
      return "data+pilot";
    case CodeComponent::Single:
      break;
  }
  return "single";
}

std::vector<std::string> secondary_codes(Signal s, System system) {
  if (s == Signal::L5) {
    switch (system) {
      case System::Galileo:
        return {"1C", "1X"};
      case System::BeiDou:
        return {"1P", "1X"};
      default:
        return {"1C"};
    }
  }
  switch (system) {
    case System::GPS:
    case System::QZSS:
      return {"2L", "2X", "2S", "2W", "2C", "5Q", "5X"};
    case System::GLONASS:
      return {"2C", "2P"};
    case System::Galileo:
      return {"7Q", "7X", "7I", "5Q", "5X", "5I"};
    case System::BeiDou:
      return s == Signal::B1I ? std::vector<std::string>{"7I", "7Q", "7X"}
                              : std::vector<std::string>{"5P", "5X"};
    default:
      return {};
  }
}

EpochResiduals epoch_residuals(const gnss::ObsEpoch& epoch, const gnss::ObsHeader& header,
                               const geo::Ecef& truth, const gnss::NavigationSet& nav,
                               const receiver::ReceiverSettings& receiver,
                               const ResidualOptions& options) {
  EpochResiduals out;
  out.time = epoch.time;
  const geo::Geodetic truth_geo = geo::to_geodetic(truth);
  const geo::EnuFrame frame(truth_geo);
  const auto& gps_klobuchar = nav.gps_klobuchar();
  const double mask = receiver.mask_deg * geo::kDegToRad;

  struct Work {
    gnss::NavigationSet::Selection selection;
    SignalResidual r;
    const gnss::ObsValue* p1 = nullptr;
    const gnss::ObsValue* p2 = nullptr;
    std::string code2;
    double f1 = 0, f2 = 0;
  };
  std::vector<Work> work;
  for (const auto& s : epoch.satellites) {
    const char letter = static_cast<char>(s.sat.system);
    if (!receiver.uses_satellite(letter, s.sat.prn) || s.sat.system == System::SBAS) {
      ++out.unused_system;
      continue;
    }
    const auto selection = nav.select(s.sat, epoch.time);
    if (!selection) {
      out.no_orbit.push_back(s.sat);
      continue;
    }
    Work w{*selection, {}, nullptr, nullptr, {}, 0, 0};
    w.r.sat = s.sat;
    // The system's own signal whatever the profile's envelope (the paper models every
    // system with the C/A envelope, but a recording holds each system's signal).
    w.r.signal = receiver::tracked_signal(letter, s.sat.prn, true, receiver.dual_frequency);
    w.p1 = find_code(s, primary_codes(w.r.signal, s.sat.system, header.beidou_b1i_band), &w.r.code);
    if (w.p1) {
      w.r.tracked = true;
      w.r.pseudorange_m = w.p1->value;
      w.r.lli = w.p1->lli;
      if (const auto* cn0 = s.get("S" + w.r.code.substr(1)); cn0 && cn0->value > 0)
        w.r.cn0_dbhz = cn0->value;
      if (options.iono == IonoMode::Auto)
        w.p2 = find_code(s, secondary_codes(w.r.signal, s.sat.system), &w.code2);
    }
    const int k =
        s.sat.system == System::GLONASS ? glonass_channel(header, s.sat, selection->record) : 0;
    w.f1 = w.r.code.empty() ? band_frequency_hz(s.sat.system, '1', k)
                            : band_frequency_hz(s.sat.system, w.r.code[1], k);
    if (w.p2) w.f2 = band_frequency_hz(s.sat.system, w.code2[1], k);
    if (w.p2 && std::abs(w.f1 - w.f2) < 1e6) w.p2 = nullptr;  // same band: no combination
    work.push_back(std::move(w));
  }

  // Pass 0 receives at the time tag (less the recorded clock offset, if any); pass 1 at the tag
  // less pass 0's clock of the signal's system.
  for (int pass = 0; pass < 2; ++pass) {
    std::map<char, std::vector<double>> per_system;
    for (auto& w : work) {
      SignalResidual& r = w.r;
      const char letter = static_cast<char>(r.sat.system);
      const auto guess = out.clock_m.find(letter);
      const double clock = pass == 0                    ? epoch.receiver_clock_s.value_or(0) * kC
                           : guess != out.clock_m.end() ? guess->second
                                                        : 0.0;
      const geo::GpsTime receive = epoch.time - clock / kC;
      const auto& sel = w.selection;
      const gnss::SignalPath path =
          gnss::signal_path([&sel](geo::GpsTime t) { return sel.evaluate(t); }, truth, receive,
                            gnss::orbit_constants(r.sat.system).omega_e);
      r.satellite = path.satellite_in_receive_frame;
      r.range_m = path.range_m;
      const geo::AzEl look = geo::look_angles(frame, path.satellite_in_receive_frame);
      r.az_deg = look.azimuth_rad * geo::kRadToDeg;
      r.el_deg = look.elevation_rad * geo::kRadToDeg;
      r.sat_clock_m = path.at_transmit.clock_s * kC;
      r.tropo_m =
          gnss::tropospheric_delay_m(truth_geo.lat_rad, truth_geo.height_m, look.elevation_rad);
      r.corrected_m = NAN;
      r.iono = IonoSource::None;
      r.iono_m = 0;
      if (!r.tracked || look.elevation_rad < mask) continue;
      r.group_delay_m = kC * group_delay_s(sel.record, r.sat.system, r.code);
      const double pc1 = r.pseudorange_m + r.sat_clock_m - r.group_delay_m;
      double pc = pc1;
      if (w.p2) {
        const double pc2 =
            w.p2->value + r.sat_clock_m - kC * group_delay_s(sel.record, r.sat.system, w.code2);
        const double a = w.f1 * w.f1, b = w.f2 * w.f2;
        pc = (a * pc1 - b * pc2) / (a - b);
        r.iono = IonoSource::DualFrequency;
        r.iono_m = pc1 - pc;
      } else if (options.iono != IonoMode::None && gps_klobuchar) {
        const double scale = (gnss::kFreqL1 / w.f1) * (gnss::kFreqL1 / w.f1);
        r.iono_m =
            scale * gnss::klobuchar_delay_m(*gps_klobuchar, truth_geo.lat_rad, truth_geo.lon_rad,
                                            look.azimuth_rad, look.elevation_rad, receive);
        r.iono = IonoSource::Klobuchar;
        pc = pc1 - r.iono_m;
      }
      r.corrected_m = pc - r.range_m - r.tropo_m;
      per_system[letter].push_back(r.corrected_m);
    }
    out.clock_m.clear();
    out.clock_signals.clear();
    for (auto& [letter, values] : per_system) {
      if (static_cast<int>(values.size()) < options.min_clock_signals) continue;
      out.clock_m[letter] = percentile(values, 0.5);
      out.clock_signals[letter] = static_cast<int>(values.size());
    }
  }
  for (auto& w : work) {
    SignalResidual& r = w.r;
    if (r.el_deg * geo::kDegToRad < mask) {
      ++out.below_mask;
      continue;
    }
    if (!r.tracked) ++out.no_pseudorange;
    const auto it = out.clock_m.find(static_cast<char>(r.sat.system));
    if (std::isfinite(r.corrected_m) && it != out.clock_m.end())
      r.residual_m = r.corrected_m - it->second;
    out.signals.push_back(std::move(r));
  }
  return out;
}

}  // namespace canyon::validate
