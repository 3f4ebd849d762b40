#pragma once
// The ranging signals canyon models, by their spreading-code chip rate and chip shape (what
// sets the code-multipath envelope) and their carrier (what sets the wall's Fresnel
// coefficients and the free-space loss):
//   L1CA  GPS / QZSS L1 C/A        BPSK(1)            1.023 Mchip/s  1575.42 MHz
//   E1    Galileo E1 OS (B + C)    MBOC: CBOC(6,1,1/11) 1.023        1575.42
//   B1I   BeiDou B1I               BPSK(2)            2.046          1561.098
//   B1C   BeiDou B1C (data+pilot)  MBOC: BOC(1,1) + QMBOC(6,1,4/33)   1575.42
//   G1    GLONASS L1OF             BPSK(0.5)          0.511          1602 (channel 0)
//   L5    GPS/QZSS L5, Galileo E5a, BeiDou B2a: BPSK(10) 10.23      1176.45
//
// Correlation of the composite MBOC signals: the data and pilot channels tracked together,
// power-weighted, so the cross terms between their BOC(1,1) and BOC(6,1) parts cancel (they
// have opposite signs on E1-B and E1-C, and are in quadrature on B1C):
//   R = (10/11) R_BOC(1,1) + (1/11) R_BOC(6,1)
// for both E1 and B1C (B1C: 1/4 data BOC(1,1), 3/4 pilot with 29/33 BOC(1,1) and 4/33 BOC(6,1)
// gives the same 10/11 and 1/11). A receiver correlating with a BOC(1,1) replica only (many
// phones) sees sqrt(10/11) R_BOC(1,1) plus a cross term; behind a front end narrower than
// ~12 MHz the BOC(6,1) part is filtered out and both reduce to BOC(1,1).

#include <cstdint>
#include <string>

namespace canyon::receiver {

enum class Signal : std::uint8_t { L1CA, E1, B1I, B1C, G1, L5 };
inline constexpr int kSignals = 6;

struct SignalSpec {
  Signal id;
  const char* name;      // L1CA, E1, B1I, B1C, G1, L5
  double chip_rate_mhz;  // spreading-code chips per microsecond
  double carrier_mhz;
  // Chip shape: a mix of (up to) two sine-phased BOC waveforms, each `segments` half-periods of
  // the subcarrier per chip with alternating signs (1 segment = BPSK), power fractions
  // 1 - weight_b and weight_b.
  int segments_a = 1, segments_b = 0;
  double weight_b = 0;
  bool l5_band = false;  // behind the receiver's L5/E5a front end
};

const SignalSpec& signal_spec(Signal s);
const char* to_string(Signal s);
// Throws std::invalid_argument listing the names.
Signal signal_from_string(const std::string& name);
// c / chip rate, metres.
double chip_length_m(Signal s);
// Carrier wavelength [m].
double carrier_wavelength_m(Signal s);

// The signal a receiver tracks for a satellite of `system` (RINEX letter G, R, E, C, J) and
// `prn`: the first-frequency signal, or its L5-band signal when `l5` and the satellite
// broadcasts one (Galileo: all; QZSS: all; BeiDou: BDS-3, PRN >= 19, B2a). GPS L5 needs the
// satellite's block (IIF or III), which no broadcast navigation file tells: GPS stays on L1 C/A.
// `per_signal` false: L1 C/A for every system (the paper's single envelope).
Signal tracked_signal(char system, int prn, bool per_signal, bool l5);
bool has_l5_signal(char system, int prn);

}  // namespace canyon::receiver
