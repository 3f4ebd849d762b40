// RINEX 2.1x / 3.0x observation reader (rinex_obs.hpp). Layouts from the RINEX 2.11 and
// 3.05 format descriptions (IGS/RTCM-SC104): header labels in columns 61-80; RINEX 3 epochs
// start with '>' and carry one line per satellite (A3 then 16-column observations, F14.3 + LLI +
// SSI); RINEX 2 epochs list up to 12 satellites per line and 5 observations per line.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string_view>

#include "canyon/core/error.hpp"
#include "canyon/core/line_reader.hpp"
#include "canyon/core/numbers.hpp"
#include "canyon/gnss/rinex_obs.hpp"

namespace canyon::gnss {
namespace {

constexpr std::size_t kObsWidth = 16;  // F14.3 + LLI + SSI

std::string_view label_of(std::string_view line) {
  return trim(column(line, 60, 20));
}

int int_field(const LineReader& in, std::string_view field, const char* what) {
  const auto v = parse_long(field);
  const auto i = v ? to_int(*v) : std::nullopt;
  if (!i) in.fail(std::string("bad ") + what + " '" + std::string(trim(field)) + "'");
  return *i;
}

// A blank field is 0 (LLI, SSI, flags left blank).
int digit_field(const LineReader& in, std::string_view field, const char* what) {
  if (trim(field).empty()) return 0;
  return int_field(in, field, what);
}

double double_field(const LineReader& in, std::string_view field, const char* what) {
  const auto v = parse_double(field);
  if (!v || !std::isfinite(*v))
    in.fail(std::string("bad ") + what + " '" + std::string(trim(field)) + "'");
  return *v;
}

geo::TimeScale scale_of_code(const LineReader& in, std::string_view code, char file_system) {
  const std::string_view c = trim(code);
  if (c.empty()) {  // RINEX 3: the file's system decides; mixed and GPS files are GPST
    switch (file_system) {
      case 'R':
        return geo::TimeScale::GLONASST;
      case 'E':
        return geo::TimeScale::GST;
      case 'C':
        return geo::TimeScale::BDT;
      case 'J':
        return geo::TimeScale::QZSST;
      case 'I':
        return geo::TimeScale::IRNSST;
      default:
        return geo::TimeScale::GPST;
    }
  }
  if (c == "GPS") return geo::TimeScale::GPST;
  if (c == "GLO") return geo::TimeScale::GLONASST;
  if (c == "GAL") return geo::TimeScale::GST;
  if (c == "BDT") return geo::TimeScale::BDT;
  if (c == "QZS") return geo::TimeScale::QZSST;
  if (c == "IRN") return geo::TimeScale::IRNSST;
  in.fail("unknown time system '" + std::string(c) + "' (GPS, GLO, GAL, BDT, QZS, IRN)");
}

geo::GpsTime civil_time(const LineReader& in, int year, int month, int day, int hour, int minute,
                        double second, geo::TimeScale scale) {
  try {
    return geo::to_gps_time({year, month, day, hour, minute, second}, scale);
  } catch (const std::exception& e) {
    in.fail(std::string("bad epoch time: ") + e.what());
  }
}

// "yyyy mm dd hh mm ss.sssssss" of TIME OF FIRST/LAST OBS (6I6 then F13.7 at columns 1-43).
geo::GpsTime header_time(const LineReader& in, std::string_view line, geo::TimeScale scale) {
  return civil_time(
      in, int_field(in, column(line, 0, 6), "year"), int_field(in, column(line, 6, 6), "month"),
      int_field(in, column(line, 12, 6), "day"), int_field(in, column(line, 18, 6), "hour"),
      int_field(in, column(line, 24, 6), "minute"),
      double_field(in, column(line, 30, 13), "seconds"), scale);
}

// A header list of `count` items, `per_line` to a line, continued on lines of the same label
// (observation types, GLONASS slots): `item(line, k)` reads the k-th item of a line.
template <class Item>
void read_continued(LineReader& in, std::string line, std::string_view label, int count,
                    int per_line, Item&& item) {
  for (int read = 0;;) {
    for (int k = 0; k < per_line && read < count; ++k, ++read) item(line, k);
    if (read >= count) return;
    if (!in.next(line))
      in.fail("truncated header: " + std::string(label) + " continues past the end");
    if (label_of(line) != label) in.fail("expected the continuation of " + std::string(label));
  }
}

// The observation codes of one system: 13 per line at columns 8-59, continuation lines blank
// in columns 1-6.
std::vector<std::string> read_v3_types(LineReader& in, const std::string& first) {
  const int count = int_field(in, column(first, 3, 3), "number of observation types");
  if (count < 0 || count > 999) in.fail("number of observation types out of range");
  std::vector<std::string> codes;
  read_continued(in, first, "SYS / # / OBS TYPES", count, 13, [&](const std::string& line, int k) {
    if (k == 0 && !codes.empty() && line[0] != ' ')
      in.fail("continuation of SYS / # / OBS TYPES must start blank");
    const std::string code(trim(column(line, 7 + 4 * static_cast<std::size_t>(k), 3)));
    if (code.size() != 3) in.fail("bad observation code '" + code + "'");
    codes.push_back(code);
  });
  return codes;
}

// RINEX 2: 9 types per line at columns 11-60.
std::vector<std::string> read_v2_types(LineReader& in, const std::string& first) {
  const int count = int_field(in, column(first, 0, 6), "number of observation types");
  if (count < 0 || count > 99) in.fail("number of observation types out of range");
  std::vector<std::string> codes;
  read_continued(in, first, "# / TYPES OF OBSERV", count, 9, [&](const std::string& line, int k) {
    const std::string code(trim(column(line, 10 + 6 * static_cast<std::size_t>(k), 2)));
    if (code.size() != 2) in.fail("bad observation type '" + code + "'");
    codes.push_back(code);
  });
  return codes;
}

// GLONASS SLOT / FRQ #: "nnn Rxx fff Rxx fff ..." (8 per line).
void read_glonass_slots(LineReader& in, const std::string& first, ObsHeader& h) {
  const int count = int_field(in, column(first, 0, 3), "number of GLONASS slots");
  if (count < 0 || count > 99) in.fail("number of GLONASS slots out of range");
  read_continued(in, first, "GLONASS SLOT / FRQ #", count, 8, [&](const std::string& line, int k) {
    const std::size_t at = 4 + 7 * static_cast<std::size_t>(k);
    const auto sat = SatelliteId::parse(trim(column(line, at, 3)));
    if (!sat || sat->system != System::GLONASS)
      in.fail("bad GLONASS slot '" + std::string(trim(column(line, at, 3))) + "'");
    const int f = int_field(in, column(line, at + 4, 2), "GLONASS frequency number");
    if (f < -7 || f > 6) in.fail("GLONASS frequency number out of range -7..6");
    h.glonass_frequency[sat->prn] = f;
  });
}

ObsHeader read_header(LineReader& in) {
  ObsHeader h;
  h.path = in.path();
  std::string line;
  if (!in.next(line)) in.fail("empty file (expected a RINEX header)");
  if (line.size() < 61 || line.find("RINEX VERSION / TYPE") != 60)
    in.fail("not a RINEX file: first line lacks 'RINEX VERSION / TYPE' in columns 61-80");
  h.version = double_field(in, column(line, 0, 9), "RINEX version");
  if (h.version < 2.0 || h.version >= 4.0)
    in.fail("RINEX observation version " + std::string(trim(column(line, 0, 9))) +
            " is not supported (2.10-2.11, 3.00-3.05)");
  if (line.size() < 21 || line[20] != 'O')
    in.fail(std::string("not an observation file: RINEX file type '") +
            (line.size() > 20 ? line[20] : ' ') + "'");
  h.system = line.size() > 40 && line[40] != ' ' ? line[40] : 'G';
  if (h.system != 'M' && !system_from_letter(h.system))
    in.fail(std::string("unknown satellite system '") + h.system + "' in the header");
  std::string first_line, last_line;
  for (;;) {
    if (!in.next(line)) in.fail("truncated header: no 'END OF HEADER' line");
    const std::string_view label = label_of(line);
    if (label == "END OF HEADER") break;
    if (label == "MARKER NAME") {
      h.marker = std::string(trim(column(line, 0, 60)));
    } else if (label == "REC # / TYPE / VERS") {
      h.receiver_type = std::string(trim(column(line, 20, 20)));
    } else if (label == "ANT # / TYPE") {
      h.antenna_type = std::string(trim(column(line, 20, 20)));
    } else if (label == "APPROX POSITION XYZ") {
      std::array<double, 3> p{};
      for (int k = 0; k < 3; ++k)
        p[k] = double_field(in, column(line, 14 * static_cast<std::size_t>(k), 14),
                            "approximate position");
      if (p[0] != 0 || p[1] != 0 || p[2] != 0) h.approx_position = p;
    } else if (label == "ANTENNA: DELTA H/E/N") {
      for (int k = 0; k < 3; ++k)
        h.antenna_delta_hen[k] =
            double_field(in, column(line, 14 * static_cast<std::size_t>(k), 14), "antenna delta");
    } else if (label == "INTERVAL") {
      h.interval_s = double_field(in, column(line, 0, 10), "interval");
    } else if (label == "LEAP SECONDS") {
      h.leap_seconds = int_field(in, column(line, 0, 6), "leap seconds");
    } else if (label == "SYS / # / OBS TYPES") {
      if (h.version < 3.0) in.fail("SYS / # / OBS TYPES in a RINEX 2 file");
      const char sys = line[0];
      if (!system_from_letter(sys)) in.fail(std::string("unknown system '") + sys + "'");
      h.types[sys] = read_v3_types(in, line);
    } else if (label == "# / TYPES OF OBSERV") {
      if (h.version >= 3.0) in.fail("# / TYPES OF OBSERV in a RINEX 3 file");
      h.rinex2_types = read_v2_types(in, line);
    } else if (label == "GLONASS SLOT / FRQ #") {
      read_glonass_slots(in, line, h);
    } else if (label == "TIME OF FIRST OBS") {
      first_line = line;
    } else if (label == "TIME OF LAST OBS") {
      last_line = line;
    }
  }
  // The time system: TIME OF FIRST OBS columns 49-51. RINEX 2: blank is GPS except in pure
  // GLONASS files (UTC then, RINEX 2.11 5.6); GLONASS time only when the header says GLO.
  const std::string_view time_code = trim(column(first_line, 48, 3));
  if (h.version < 3.0 && time_code.empty())
    h.time_scale = h.system == 'R' ? geo::TimeScale::UTC : geo::TimeScale::GPST;
  else
    h.time_scale = scale_of_code(in, time_code, h.system);
  if (!first_line.empty()) h.first_obs = header_time(in, first_line, h.time_scale);
  if (!last_line.empty()) h.last_obs = header_time(in, last_line, h.time_scale);
  if (h.version < 3.0) {
    if (h.rinex2_types.empty()) in.fail("no '# / TYPES OF OBSERV' in the header");
    const std::vector<char> systems = h.system == 'M'
                                          ? std::vector<char>{'G', 'R', 'E', 'S', 'J', 'C', 'I'}
                                          : std::vector<char>{h.system};
    for (char s : systems) {
      auto& codes = h.types[s];
      for (const auto& t : h.rinex2_types) codes.push_back(rinex3_code(s, t));
    }
  } else if (h.types.empty()) {
    in.fail("no 'SYS / # / OBS TYPES' in the header");
  }
  if (h.version < 3.03) {
    const auto c = h.types.find('C');
    if (c != h.types.end())
      for (const auto& code : c->second)
        if (code.size() == 3 && code[1] == '1' && (code[2] == 'I' || code[2] == 'Q'))
          h.beidou_b1i_band = '1';
  }
  return h;
}

// One observation field (value, LLI, SSI) at `at`; false when blank.
bool read_value(const LineReader& in, std::string_view line, std::size_t at, ObsValue& v) {
  const std::string_view field = column(line, at, 14);
  if (trim(field).empty()) return false;
  const auto value = parse_double(field);
  if (!value || !std::isfinite(*value))
    in.fail("observation at column " + std::to_string(at + 1) + " ('" + std::string(trim(field)) +
            "') is not a number");
  v.value = *value;
  v.lli = digit_field(in, column(line, at + 14, 1), "loss-of-lock indicator");
  v.ssi = digit_field(in, column(line, at + 15, 1), "signal strength");
  return true;
}

// An epoch record's flag and count checked; an event (flags 2-5: `count` special records
// follow, header lines or comments) skipped and counted. True when it was one.
bool skip_event(LineReader& in, int flag, int count, ObsReadCounts& counts) {
  if (count < 0) in.fail("negative number of satellites");
  if (flag > 6) in.fail("epoch flag " + std::to_string(flag) + " is not 0-6");
  if (flag < 2 || flag > 5) return false;
  ++counts.event_records;
  std::string line;
  for (int k = 0; k < count; ++k)
    if (!in.next(line)) in.fail("file ends inside an event record");
  return true;
}

}  // namespace

std::string rinex3_code(char system, const std::string& t) {
  if (t.size() != 2) return "";
  const char kind = t[0], band = t[1];
  if (band < '1' || band > '8') return "";
  // Band 1-2 of GPS, GLONASS, SBAS and QZSS are C/A (or L2C) unless P; others the combined 'X'.
  const bool legacy = system == 'G' || system == 'R' || system == 'S' || system == 'J';
  switch (kind) {
    case 'C':
      // C1 is C/A; C2 is GLONASS C/A or GPS/QZSS L2C (M+L, 'X'); other bands combined.
      if (legacy && (band == '1' || system == 'R')) return std::string("C") + band + 'C';
      return std::string("C") + band + 'X';
    case 'P':
      return std::string("C") + band + (system == 'R' ? 'P' : 'W');
    case 'L':
    case 'D':
    case 'S':
      if (legacy && band == '1') return std::string(1, kind) + band + 'C';
      if (legacy && band == '2') return std::string(1, kind) + band + (system == 'R' ? 'P' : 'W');
      return std::string(1, kind) + band + 'X';
    default:
      return "";
  }
}

bool is_rinex_obs(const std::string& path) {
  const std::string head = read_head(path, 256);
  const std::size_t eol = head.find('\n');
  const std::string first = head.substr(0, eol);
  return first.find("RINEX VERSION / TYPE") == 60 && first.size() > 20 && first[20] == 'O';
}

RinexObsReader::RinexObsReader(const std::string& path) : in_(std::make_unique<LineReader>(path)) {
  header_ = read_header(*in_);
}

RinexObsReader::~RinexObsReader() = default;

bool RinexObsReader::next(ObsEpoch& epoch) {
  for (;;) {
    if (!(header_.version < 3.0 ? next_v2(epoch) : next_v3(epoch))) return false;
    // Flag 6: the satellites' lines are cycle slips found after the fact, in the observation
    // layout, not observations of that instant.
    if (epoch.flag != 6) break;
    ++counts_.cycle_slip_records;
  }
  ++counts_.epochs;
  return true;
}

bool RinexObsReader::next_v3(ObsEpoch& epoch) {
  LineReader& in = *in_;
  std::string line;
  for (;;) {
    if (!in.next(line)) return false;
    if (trim(line).empty()) continue;
    if (line[0] != '>')
      in.fail("expected an epoch record starting with '>', found '" +
              std::string(trim(line).substr(0, 20)) + "'");
    const int flag = digit_field(in, column(line, 31, 1), "epoch flag");
    const int count = int_field(in, column(line, 32, 3), "number of satellites");
    if (skip_event(in, flag, count, counts_)) continue;
    epoch = ObsEpoch{};
    epoch.line = static_cast<int>(in.line_number());
    epoch.flag = flag;
    epoch.time = civil_time(
        in, int_field(in, column(line, 2, 4), "year"), int_field(in, column(line, 7, 2), "month"),
        int_field(in, column(line, 10, 2), "day"), int_field(in, column(line, 13, 2), "hour"),
        int_field(in, column(line, 16, 2), "minute"),
        double_field(in, column(line, 18, 11), "seconds"), header_.time_scale);
    if (!trim(column(line, 41, 15)).empty())
      epoch.receiver_clock_s = double_field(in, column(line, 41, 15), "receiver clock offset");
    epoch.satellites.reserve(static_cast<std::size_t>(count));
    for (int k = 0; k < count; ++k) {
      if (!in.next(line))
        in.fail("file ends inside an epoch (" + std::to_string(count) + " satellites announced, " +
                std::to_string(k) + " read)");
      if (!line.empty() && line[0] == '>')
        in.fail("epoch record ends early: " + std::to_string(count) + " satellites announced, " +
                std::to_string(k) + " read");
      const std::string_view id = column(line, 0, 3);
      const char letter = id.empty() ? ' ' : id[0];
      const auto types = header_.types.find(letter);
      const auto sat = SatelliteId::parse(id);
      if (!sat || types == header_.types.end()) {
        // A known system the header declares no observation types for: malformed.
        if (sat || system_from_letter(letter))
          in.fail("satellite " + std::string(trim(id)) +
                  " of a system without observation types in the header");
        ++counts_.unknown_systems;
        continue;
      }
      ObsSatellite s;
      s.sat = *sat;
      for (std::size_t j = 0; j < types->second.size(); ++j) {
        ObsValue v;
        if (read_value(in, line, 3 + kObsWidth * j, v)) s.values.emplace(types->second[j], v);
      }
      epoch.satellites.push_back(std::move(s));
    }
    return true;
  }
}

bool RinexObsReader::next_v2(ObsEpoch& epoch) {
  LineReader& in = *in_;
  std::string line;
  for (;;) {
    if (!in.next(line)) return false;
    if (trim(line).empty()) continue;
    const int flag = digit_field(in, column(line, 28, 1), "epoch flag");
    const int count = int_field(in, column(line, 29, 3), "number of satellites");
    if (skip_event(in, flag, count, counts_)) continue;
    epoch = ObsEpoch{};
    epoch.line = static_cast<int>(in.line_number());
    epoch.flag = flag;
    int year = int_field(in, column(line, 0, 3), "year");
    if (year < 0 || year > 99) in.fail("two-digit year out of range");
    year += year < 80 ? 2000 : 1900;  // RINEX 2: 80-99 are 1980-1999
    epoch.time = civil_time(in, year, int_field(in, column(line, 3, 3), "month"),
                            int_field(in, column(line, 6, 3), "day"),
                            int_field(in, column(line, 9, 3), "hour"),
                            int_field(in, column(line, 12, 3), "minute"),
                            double_field(in, column(line, 15, 11), "seconds"), header_.time_scale);
    if (!trim(column(line, 68, 12)).empty())
      epoch.receiver_clock_s = double_field(in, column(line, 68, 12), "receiver clock offset");
    // The satellite list: 12 per line, continuation lines with the list at columns 33-68.
    std::vector<std::string> ids;
    for (;;) {
      for (int k = 0; k < 12 && static_cast<int>(ids.size()) < count; ++k) {
        std::string id(column(line, 32 + 3 * static_cast<std::size_t>(k), 3));
        if (id.size() < 3) in.fail("satellite list shorter than announced");
        if (id[0] == ' ') id[0] = header_.system == 'M' ? 'G' : header_.system;
        ids.push_back(id);
      }
      if (static_cast<int>(ids.size()) >= count) break;
      if (!in.next(line)) in.fail("file ends inside an epoch's satellite list");
    }
    const std::size_t ntypes = header_.rinex2_types.size();
    const std::size_t lines_per_sat = (ntypes + 4) / 5;
    for (const auto& id : ids) {
      const auto sat = SatelliteId::parse(id);
      const auto types = header_.types.find(id[0]);
      const bool known = sat && types != header_.types.end();
      ObsSatellite s;
      if (known) s.sat = *sat;
      for (std::size_t l = 0; l < lines_per_sat; ++l) {  // parsed as read: errors name the line
        if (!in.next(line)) in.fail("file ends inside an epoch's observations");
        for (std::size_t j = 5 * l; known && j < std::min(ntypes, 5 * l + 5); ++j) {
          ObsValue v;
          const std::string& code = types->second[j];
          if (read_value(in, line, kObsWidth * (j % 5), v) && !code.empty())
            s.values.emplace(code, v);
        }
      }
      if (!known) {
        ++counts_.unknown_systems;
        continue;
      }
      epoch.satellites.push_back(std::move(s));
    }
    return true;
  }
}

}  // namespace canyon::gnss
