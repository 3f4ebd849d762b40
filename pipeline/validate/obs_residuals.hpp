#pragma once
// The measured pseudorange error of every observed signal at a known antenna position: the
// chain GNSS researchers use to label signals (e.g. Hsu 2018; Groves et al. 2013 for the 3D-
// mapping-aided receivers):
//
//   corrected = P - range + c (dt_sat - g) - T - I
//   residual  = corrected - clock(system, epoch)
//
// P the recorded pseudorange of the signal the receiver profile tracks; range the geometric
// range from the truth to the satellite at transmission (light-time iteration, Earth rotation
// during the flight: gnss::signal_path); dt_sat the broadcast satellite clock at transmission
// (relativistic term included); g the signal's broadcast group delay (GPS/QZSS TGD, Galileo
// BGD, BeiDou TGD1/TGD2; none for GLONASS); T Saastamoinen's troposphere; I the ionosphere:
// from the two frequencies where both pseudoranges are recorded (the iono-free combination of
// the group-delay-corrected pseudoranges, so the residual is that combination's), else the
// GPS broadcast Klobuchar model scaled to the carrier, else none (IonoSource says which).
//
// The receiver clock: one per system and epoch (so the inter-system time offsets and biases
// need no model), the median of `corrected` over that system's signals above the mask. It uses
// no prediction of the 3D model, so the residual is not circular with what it validates; the
// median tolerates fewer than half the signals biased (NLOS adds range: a biased median would
// shift every residual of the epoch down by the same amount, which shows as a negative median
// residual of the LOS class). Fewer than `min_clock_signals` signals: no clock, no residuals.
// Two passes: the reception instant is the time tag minus the first pass's clock.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "canyon/geo/ellipsoid.hpp"
#include "canyon/gnss/navigation_set.hpp"
#include "canyon/gnss/rinex_obs.hpp"
#include "canyon/receiver/receiver_settings.hpp"
#include "canyon/receiver/signal.hpp"

namespace canyon::validate {

enum class IonoMode { Auto, Broadcast, None };  // Auto: two frequencies where recorded
enum class IonoSource { DualFrequency, Klobuchar, None };
const char* to_string(IonoSource s);                   // dual | klobuchar | none
IonoMode iono_mode_from_string(const std::string& s);  // auto | broadcast | none
const char* to_string(IonoMode m);

// The elevation mask is the receiver's (ReceiverSettings::mask_deg).
struct ResidualOptions {
  IonoMode iono = IonoMode::Auto;
  int min_clock_signals = 3;
};

struct SignalResidual {
  gnss::SatelliteId sat;
  receiver::Signal signal = receiver::Signal::L1CA;
  std::string code;  // the pseudorange's RINEX code, e.g. C1C (empty: none recorded)
  double az_deg = 0, el_deg = 0;
  geo::Ecef satellite{0, 0, 0};  // at transmission, in the reception instant's frame
  bool tracked = false;          // the pseudorange is recorded
  double cn0_dbhz = NAN;         // the S observation of the same signal
  int lli = 0;
  double pseudorange_m = NAN, range_m = 0, sat_clock_m = 0, group_delay_m = 0;
  double tropo_m = 0, iono_m = 0;
  IonoSource iono = IonoSource::None;
  double corrected_m = NAN;  // receiver clock + error
  double residual_m = NAN;   // error (NaN: no clock for its system at this epoch)
};

struct EpochResiduals {
  geo::GpsTime time;                        // the time tag (GPST)
  std::vector<SignalResidual> signals;      // observed satellites with an orbit, above the mask
  std::map<char, double> clock_m;           // per system letter
  std::map<char, int> clock_signals;        // how many signals each clock came from
  std::vector<gnss::SatelliteId> no_orbit;  // observed, no navigation record for the instant
  long below_mask = 0, unused_system = 0, no_pseudorange = 0;
};

// The profile's signal of a satellite and the RINEX codes (band + attribute, most common first)
// of its pseudorange; the second frequency's for the iono-free combination.
std::vector<std::string> primary_codes(receiver::Signal s, gnss::System system,
                                       char beidou_b1i_band);
std::vector<std::string> secondary_codes(receiver::Signal s, gnss::System system);

// Which component of a signal a RINEX 3 observation code (e.g. C1C, S5Q) measures, where the
// signal has a data and a pilot part (RINEX 3.05 Table 4-5 ff.): Galileo 1B/1C/1X and
// 5I/5Q/5X, 7I/7Q/7X, 8I/8Q/8X; GPS/QZSS L1C 1S/1L/1X and L5 5I/5Q/5X; BeiDou 1D/1P/1X,
// 5D/5P/5X, 7D/7P/7Z. `Single`: a signal of one component (GPS C/A, GLONASS, BeiDou B1I) or a
// code this table does not know.
enum class CodeComponent { Single, Data, Pilot, Both };
CodeComponent code_component(gnss::System system, const std::string& code);
const char* to_string(CodeComponent c);  // single | data | pilot | data+pilot

EpochResiduals epoch_residuals(const gnss::ObsEpoch& epoch, const gnss::ObsHeader& header,
                               const geo::Ecef& truth, const gnss::NavigationSet& nav,
                               const receiver::ReceiverSettings& receiver,
                               const ResidualOptions& options);

}  // namespace canyon::validate
