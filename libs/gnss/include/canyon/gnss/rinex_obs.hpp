#pragma once
// RINEX observation file reader: versions 2.10-2.11 and 3.00-3.05, plain or gzip-compressed,
// single-system or mixed. Streams: the header is read on opening, then one epoch at a time, so
// a day at 1 Hz never needs the whole file in memory.
//
// What is kept of each observation: the value (blank = not tracked, absent from the map), the
// loss-of-lock indicator and the signal-strength digit (0 = unknown). Observation codes are
// the header's own, in RINEX 3 notation (RINEX 2 types become their RINEX 3 equivalents: C1 ->
// C1C, P2 -> C2W, L1 -> L1C, S1 -> S1C, ...; the original is in `rinex2_types`). RINEX 3.02's
// BeiDou band "1" (C1I, C1Q) is B1I, which RINEX 3.03 renumbered band "2": both are read as
// the header declares and `beidou_b1i_band` says which.
//
// Event records (flags 2-5) and cycle-slip records (flag 6) are read and counted, never
// returned as observations; flag 1 epochs (power failure before the epoch) are returned with
// their flag. Every malformed line is an InputError naming the file, the line and the problem.

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "canyon/geo/time.hpp"
#include "canyon/gnss/satellite.hpp"

namespace canyon {
class LineReader;
}

namespace canyon::gnss {

struct ObsValue {
  double value = 0;
  int lli = 0;  // loss-of-lock indicator (bit 0: lost lock, bit 1: half-cycle ambiguity)
  int ssi = 0;  // signal strength 1-9, 0 = unknown
};

struct ObsHeader {
  std::string path;
  double version = 0;
  char system = 'G';  // 'G', 'R', 'E', 'C', 'J', 'I', 'S' or 'M'
  std::string marker;
  std::string receiver_type, antenna_type;
  std::optional<std::array<double, 3>> approx_position;  // ECEF [m]
  std::array<double, 3> antenna_delta_hen{0, 0, 0};      // [m]
  double interval_s = 0;                                 // 0 = not given
  geo::TimeScale time_scale = geo::TimeScale::GPST;      // of the epochs
  std::optional<geo::GpsTime> first_obs, last_obs;
  int leap_seconds = -1;
  // Observation codes per system letter, in record order (RINEX 3 notation).
  std::map<char, std::vector<std::string>> types;
  std::vector<std::string> rinex2_types;  // RINEX 2: the header's own codes
  std::map<int, int> glonass_frequency;   // GLONASS slot -> frequency number
  char beidou_b1i_band = '2';             // '1' in files before RINEX 3.03 that use it
};

struct ObsSatellite {
  SatelliteId sat;
  std::map<std::string, ObsValue> values;  // code -> value; untracked codes absent
  const ObsValue* get(const std::string& code) const {
    auto it = values.find(code);
    return it == values.end() ? nullptr : &it->second;
  }
};

struct ObsEpoch {
  geo::GpsTime time;  // the receiver's time tag, converted to GPST
  int flag = 0;       // 0 OK, 1 power failure before this epoch
  std::optional<double> receiver_clock_s;
  std::vector<ObsSatellite> satellites;
  int line = 0;  // line of the epoch record (diagnostics)
};

// Counts of what the reader read and did not return as observations.
struct ObsReadCounts {
  long epochs = 0;
  long event_records = 0;       // epochs with flags 2-5 (their special records are skipped)
  long cycle_slip_records = 0;  // epochs with flag 6 (skipped)
  long unknown_systems = 0;     // satellite lines of a system canyon does not know
};

class RinexObsReader {
 public:
  // Opens the file and reads the header. Throws InputError.
  explicit RinexObsReader(const std::string& path);
  ~RinexObsReader();
  RinexObsReader(const RinexObsReader&) = delete;
  RinexObsReader& operator=(const RinexObsReader&) = delete;

  const ObsHeader& header() const { return header_; }
  const ObsReadCounts& counts() const { return counts_; }
  // The next epoch with observations; false at the end of the file. Throws InputError.
  bool next(ObsEpoch& epoch);

 private:
  bool next_v3(ObsEpoch& epoch);
  bool next_v2(ObsEpoch& epoch);
  std::unique_ptr<LineReader> in_;
  ObsHeader header_;
  ObsReadCounts counts_;
};

// Whether the file's first line declares a RINEX observation file ('O' in column 21).
bool is_rinex_obs(const std::string& path);

// The RINEX 3 code of a RINEX 2 observation type of `system` ("C1" -> "C1C", "P2" -> "C2W",
// "L2" of GPS -> "L2W", "S5" -> "S5X", ...); empty when it has none.
std::string rinex3_code(char system, const std::string& rinex2_type);

}  // namespace canyon::gnss
