#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "canyon/core/error.hpp"
#include "canyon/core/line_reader.hpp"
#include "canyon/core/numbers.hpp"
#include "canyon/gnss/sp3.hpp"

namespace canyon::gnss {
namespace {

// `code`: the %c line's time-system field, trimmed.
geo::TimeScale sp3_time_scale(std::string_view code, const LineReader& in) {
  if (code.empty() || code == "GPS" || code == "ccc") return geo::TimeScale::GPST;
  if (code == "GLO" || code == "UTC") return geo::TimeScale::UTC;
  if (code == "GAL") return geo::TimeScale::GST;
  if (code == "BDT") return geo::TimeScale::BDT;
  if (code == "TAI") return geo::TimeScale::TAI;
  if (code == "QZS") return geo::TimeScale::QZSST;
  if (code == "IRN") return geo::TimeScale::IRNSST;
  in.fail("unknown SP3 time system '" + std::string(code) + "'");
}

long int_field(const LineReader& in, std::string_view field, const char* what) {
  const auto v = parse_long(field);
  if (!v) in.fail(std::string("bad ") + what + " '" + std::string(trim(field)) + "'");
  return *v;
}

}  // namespace

Sp3File read_sp3(const std::string& path) {
  LineReader in(path);
  Sp3File out;
  out.path = path;
  std::string line;
  if (!in.next(line)) throw InputError(path, 0, "empty file (expected an SP3 header)");
  if (line.size() < 2 || line[0] != '#' || line[1] < 'a' || line[1] > 'd') {
    in.fail("not an SP3 file: first line must start with '#a'..'#d'");
  }
  out.version = line[1];
  out.coordinate_frame = std::string(trim(column(line, 46, 5)));
  geo::TimeScale scale = geo::TimeScale::GPST;
  bool time_system_seen = false;
  geo::GpsTime epoch;
  bool have_epoch = false;
  while (in.next(line)) {
    if (line.starts_with("%c") && !time_system_seen) {
      time_system_seen = true;
      if (out.version >= 'c') {
        const std::string_view code = trim(column(line, 9, 3));
        scale = sp3_time_scale(code, in);
        if (!code.empty() && code != "ccc") out.time_system = std::string(code);
      }
      continue;
    }
    if (line.starts_with("EOF")) break;
    if (line.starts_with("*")) {
      geo::CivilTime c;
      c.year = static_cast<int>(int_field(in, column(line, 3, 4), "epoch year"));
      c.month = static_cast<int>(int_field(in, column(line, 8, 2), "epoch month"));
      c.day = static_cast<int>(int_field(in, column(line, 11, 2), "epoch day"));
      c.hour = static_cast<int>(int_field(in, column(line, 14, 2), "epoch hour"));
      c.minute = static_cast<int>(int_field(in, column(line, 17, 2), "epoch minute"));
      const auto sec = parse_double(column(line, 20, 11));
      if (!sec) in.fail("bad epoch seconds");
      c.second = *sec;
      try {
        epoch = geo::to_gps_time(c, scale);
      } catch (const std::exception& e) {
        in.fail(std::string("bad epoch: ") + e.what());
      }
      if (have_epoch && !(epoch > out.epochs.back()))
        in.fail("epoch not after the previous one (" +
                geo::format_iso8601(out.epochs.back(), geo::TimeScale::GPST) + ")");
      out.epochs.push_back(epoch);
      have_epoch = true;
      continue;
    }
    if (line.starts_with("P")) {
      if (!have_epoch) in.fail("position record before the first epoch line");
      char sys = line.size() > 1 ? line[1] : ' ';
      if (sys == ' ') sys = 'G';  // SP3-a: blank system means GPS
      const auto system = system_from_letter(sys);
      if (!system) in.fail(std::string("unknown satellite system '") + sys + "'");
      const long prn = int_field(in, column(line, 2, 2), "satellite number");
      double xyz[3];
      for (int k = 0; k < 3; ++k) {
        const auto v = parse_double(column(line, 4 + 14 * static_cast<std::size_t>(k), 14));
        if (!v) in.fail("position component " + std::to_string(k + 1) + " is not a number");
        xyz[k] = *v;
      }
      const auto clock = parse_double(column(line, 46, 14));
      const SatelliteId sat{*system, static_cast<int>(prn)};
      if (const auto it = out.samples.find(sat);
          it != out.samples.end() && !it->second.empty() && it->second.back().time == epoch)
        in.fail("second position record for " + sat.to_string() + " in one epoch");
      if (xyz[0] == 0.0 && xyz[1] == 0.0 && xyz[2] == 0.0) {  // flagged missing
        out.missing.emplace_back(sat, epoch);
        continue;
      }
      Sp3Sample s;
      s.predicted = line.size() > 79 && line[79] == 'P';
      s.time = epoch;
      s.position = 1e3 * geo::Ecef(xyz[0], xyz[1], xyz[2]);
      if (clock && std::abs(*clock) < 999999.0) s.clock_s = *clock * 1e-6;
      out.samples[sat].push_back(s);
    }
  }
  if (out.epochs.empty()) throw InputError(path, in.line_number(), "SP3 file has no epochs");
  std::vector<double> gaps;
  for (std::size_t k = 1; k < out.epochs.size(); ++k)
    gaps.push_back(out.epochs[k] - out.epochs[k - 1]);
  if (!gaps.empty()) {
    std::nth_element(gaps.begin(), gaps.begin() + static_cast<long>(gaps.size() / 2), gaps.end());
    out.interval_s = gaps[gaps.size() / 2];
  }
  return out;
}

}  // namespace canyon::gnss
