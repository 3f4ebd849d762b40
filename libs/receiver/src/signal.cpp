#include "canyon/receiver/signal.hpp"

#include <stdexcept>

namespace canyon::receiver {
namespace {

constexpr double kSpeedOfLight = 299792458.0;

// Chip rates and carriers: IS-GPS-200 (L1 C/A), IS-GPS-705 (L5), Galileo OS SIS ICD 2.1
// (E1 CBOC(6,1,1/11), E5a), BDS SIS ICDs (B1I 2.046 Mchip/s at 1561.098 MHz; B1C MBOC;
// B2a 10.23 Mchip/s at 1176.45 MHz), GLONASS ICD 5.1 (L1OF 0.511 Mchip/s, 1602 MHz + k 0.5625).
constexpr SignalSpec kSpecs[kSignals] = {
    {Signal::L1CA, "L1CA", 1.023, 1575.42, 1, 0, 0.0, false},
    {Signal::E1, "E1", 1.023, 1575.42, 2, 12, 1.0 / 11.0, false},
    {Signal::B1I, "B1I", 2.046, 1561.098, 1, 0, 0.0, false},
    {Signal::B1C, "B1C", 1.023, 1575.42, 2, 12, 1.0 / 11.0, false},
    {Signal::G1, "G1", 0.511, 1602.0, 1, 0, 0.0, false},
    {Signal::L5, "L5", 10.23, 1176.45, 1, 0, 0.0, true},
};

}  // namespace

const SignalSpec& signal_spec(Signal s) {
  return kSpecs[static_cast<int>(s)];
}

const char* to_string(Signal s) {
  return signal_spec(s).name;
}

Signal signal_from_string(const std::string& name) {
  for (const SignalSpec& s : kSpecs)
    if (name == s.name) return s.id;
  throw std::invalid_argument("unknown signal '" + name + "' (L1CA, E1, B1I, B1C, G1, L5)");
}

double chip_length_m(Signal s) {
  return kSpeedOfLight / (signal_spec(s).chip_rate_mhz * 1e6);
}

double carrier_wavelength_m(Signal s) {
  return kSpeedOfLight / (signal_spec(s).carrier_mhz * 1e6);
}

bool has_l5_signal(char system, int prn) {
  switch (system) {
    case 'E':
    case 'J':
      return true;
    case 'C':
      return prn >= 19;  // BDS-3 MEO/IGSO/GEO: B2a
    case 'I':
      // NavIC's open service is on L5 (IRNSS SPS ICD 1.1; L1 only from the NVS series on): an
      // L1-only receiver has no NavIC, which its profile says with use_navic = false.
      return true;
    default:
      return false;
  }
}

Signal tracked_signal(char system, int prn, bool per_signal, bool l5) {
  if (!per_signal) return Signal::L1CA;
  if (l5 && has_l5_signal(system, prn)) return Signal::L5;
  switch (system) {
    case 'E':
      return Signal::E1;
    case 'C':
      return Signal::B1I;  // broadcast by every BeiDou satellite (BDS-2 and BDS-3)
    case 'R':
      return Signal::G1;
    default:
      return Signal::L1CA;  // GPS, QZSS (and SBAS)
  }
}

}  // namespace canyon::receiver
