#include "canyon/gnss/nav_file.hpp"

#include <sstream>

#include "canyon/core/error.hpp"
#include "canyon/core/line_reader.hpp"
#include "canyon/core/numbers.hpp"
#include "canyon/gnss/rinex_nav.hpp"
#include "canyon/gnss/sp3.hpp"

namespace canyon::gnss {

std::string_view to_string(NavFormat format) {
  switch (format) {
    case NavFormat::RinexNav:
      return "RINEX navigation";
    case NavFormat::Yuma:
      return "YUMA almanac";
    case NavFormat::Sem:
      return "SEM almanac";
    case NavFormat::Sp3:
      return "SP3 precise orbit";
    case NavFormat::Unknown:
      return "unknown";
  }
  return "unknown";
}

NavFormat detect_nav_format(const std::string& path) {
  const std::string head = read_head(path, 4096);
  if (head.empty()) throw InputError(path, 0, "empty file");
  std::istringstream lines(head);
  std::string first, second;
  std::getline(lines, first);
  std::getline(lines, second);
  if (first.find("RINEX VERSION / TYPE") != std::string::npos) return NavFormat::RinexNav;
  if (first.size() >= 2 && first[0] == '#' && first[1] >= 'a' && first[1] <= 'd' &&
      second.starts_with("##")) {
    return NavFormat::Sp3;
  }
  const std::string_view t = trim(first);
  if (t.starts_with("***") && head.find("ID:") != std::string::npos) return NavFormat::Yuma;
  // SEM: "<count> <name>" then "<week> <toa>".
  std::istringstream a(first), b(second);
  long count = 0, week = 0, toa = 0;
  std::string name, extra;
  if ((a >> count >> name) && (b >> week >> toa) && !(b >> extra) && count > 0 && count <= 32) {
    return NavFormat::Sem;
  }
  return NavFormat::Unknown;
}

void load_nav_file(NavigationSet& nav, const std::string& path, geo::GpsTime reference) {
  switch (detect_nav_format(path)) {
    case NavFormat::RinexNav: {
      RinexNavFile f = read_rinex_nav(path);
      auto add_counts = [&](const std::map<std::string, int>& counts, const char* what) {
        if (counts.empty()) return;
        std::string note =
            path + ": RINEX " + std::to_string(f.version).substr(0, 4) + " " + what + ":";
        for (const auto& [kind, count] : counts)
          note += " " + std::to_string(count) + " " + kind + ",";
        note.pop_back();
        nav.add_note(note);
      };
      add_counts(f.used, "records used");
      if (f.gps_klobuchar) nav.set_gps_klobuchar(*f.gps_klobuchar);
      add_counts(f.skipped, "records read and not used");
      nav.add(std::move(f.records), path);
      return;
    }
    case NavFormat::Yuma:
      nav.add(read_yuma(path, reference), path);
      return;
    case NavFormat::Sem:
      nav.add(read_sem(path, reference), path);
      return;
    case NavFormat::Sp3: {
      const Sp3File f = read_sp3(path);
      if (f.time_system != "GPS")
        nav.add_note(path + ": SP3 time system " + f.time_system + ", converted to GPST");
      if (!f.missing.empty()) {
        std::string note = path + ": SP3: " + std::to_string(f.missing.size()) +
                           " position(s) flagged missing (0.000000) skipped:";
        for (std::size_t k = 0; k < f.missing.size() && k < 5; ++k)
          note += " " + f.missing[k].first.to_string() + " at " +
                  geo::format_iso8601(f.missing[k].second, geo::TimeScale::GPST) + ",";
        note.pop_back();
        if (f.missing.size() > 5) note += ", ...";
        nav.add_note(note);
      }
      std::size_t predicted = 0, clockless = 0;
      for (const auto& [sat, samples] : f.samples)
        for (const auto& s : samples) predicted += s.predicted, clockless += !s.clock_s;
      if (predicted)
        nav.add_note(path + ": SP3: " + std::to_string(predicted) +
                     " predicted position(s) (source sp3-predicted)");
      if (clockless)
        nav.add_note(
            path + ": SP3: " + std::to_string(clockless) +
            " sample(s) without a clock (999999.999999): the broadcast clock is used there");
      nav.add(f);
      return;
    }
    case NavFormat::Unknown:
      break;
  }
  throw InputError(path, 1,
                   "unrecognised content: not a RINEX navigation file, YUMA or SEM almanac");
}

NavigationSet load_navigation(const std::vector<std::string>& files, geo::GpsTime reference,
                              double extrapolate_h) {
  NavigationSet nav;
  nav.set_extrapolation_hours(extrapolate_h);
  for (const std::string& f : files) load_nav_file(nav, f, reference);
  nav.finalize();
  return nav;
}

}  // namespace canyon::gnss
