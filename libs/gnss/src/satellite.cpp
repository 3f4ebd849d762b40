#include "canyon/gnss/satellite.hpp"

#include <cctype>
#include <cstdio>

#include "canyon/core/numbers.hpp"

namespace canyon::gnss {

std::optional<System> system_from_letter(char letter) {
  switch (letter) {
    case 'G':
      return System::GPS;
    case 'R':
      return System::GLONASS;
    case 'E':
      return System::Galileo;
    case 'C':
      return System::BeiDou;
    case 'J':
      return System::QZSS;
    case 'I':
      return System::IRNSS;
    case 'S':
      return System::SBAS;
    default:
      return std::nullopt;
  }
}

std::string_view system_name(System system) {
  switch (system) {
    case System::GPS:
      return "GPS";
    case System::GLONASS:
      return "GLONASS";
    case System::Galileo:
      return "Galileo";
    case System::BeiDou:
      return "BeiDou";
    case System::QZSS:
      return "QZSS";
    case System::IRNSS:
      return "IRNSS/NavIC";
    case System::SBAS:
      return "SBAS";
  }
  return "?";
}

geo::TimeScale time_scale(System system) {
  switch (system) {
    case System::GPS:
    case System::SBAS:
      return geo::TimeScale::GPST;
    case System::GLONASS:
      return geo::TimeScale::UTC;  // RINEX gives GLONASS epochs in UTC
    case System::Galileo:
      return geo::TimeScale::GST;
    case System::BeiDou:
      return geo::TimeScale::BDT;
    case System::QZSS:
      return geo::TimeScale::QZSST;
    case System::IRNSS:
      return geo::TimeScale::IRNSST;
  }
  return geo::TimeScale::GPST;
}

int system_rank(System system) {
  switch (system) {
    case System::GPS:
      return 0;
    case System::GLONASS:
      return 1;
    case System::Galileo:
      return 2;
    case System::BeiDou:
      return 3;
    case System::QZSS:
      return 4;
    case System::IRNSS:
      return 5;
    case System::SBAS:
      return 6;
  }
  return 7;
}

std::string SatelliteId::to_string() const {
  char out[8];
  std::snprintf(out, sizeof out, "%c%02d", static_cast<char>(system), prn);
  return out;
}

std::optional<SatelliteId> SatelliteId::parse(std::string_view text) {
  text = trim(text);
  if (text.size() < 2) return std::nullopt;
  const auto system = system_from_letter(text.front());
  if (!system) return std::nullopt;
  const auto number = parse_long(text.substr(1));
  if (!number || *number < 1 || *number > 99) return std::nullopt;
  return SatelliteId{*system, static_cast<int>(*number)};
}

}  // namespace canyon::gnss
