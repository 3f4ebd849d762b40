// ISO 8601 parsing with an explicit time-scale designator (see time.hpp).
#include <cctype>
#include <charconv>
#include <stdexcept>
#include <string>

#include "canyon/geo/time.hpp"

namespace canyon::geo {
namespace {

int digits(std::string_view text, std::size_t pos, std::size_t count, const char* what) {
  if (pos + count > text.size()) throw std::invalid_argument(std::string("missing ") + what);
  int value = 0;
  for (std::size_t i = pos; i < pos + count; ++i) {
    if (!std::isdigit(static_cast<unsigned char>(text[i])))
      throw std::invalid_argument(std::string("expected digits for ") + what);
    value = value * 10 + (text[i] - '0');
  }
  return value;
}

void expect(std::string_view text, std::size_t pos, char c) {
  if (pos >= text.size() || text[pos] != c)
    throw std::invalid_argument(std::string("expected '") + c + "' at position " +
                                std::to_string(pos + 1));
}

}  // namespace

GpsTime parse_iso8601(std::string_view text) {
  const std::string original(text);
  try {
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())))
      text.remove_suffix(1);
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front())))
      text.remove_prefix(1);
    CivilTime c;
    c.year = digits(text, 0, 4, "year");
    expect(text, 4, '-');
    c.month = digits(text, 5, 2, "month");
    expect(text, 7, '-');
    c.day = digits(text, 8, 2, "day");
    if (text.size() <= 10 || (text[10] != 'T' && text[10] != 't' && text[10] != ' '))
      throw std::invalid_argument("expected 'T' and a time of day after the date");
    c.hour = digits(text, 11, 2, "hour");
    expect(text, 13, ':');
    c.minute = digits(text, 14, 2, "minute");
    std::size_t pos = 16;
    c.second = 0;
    if (pos < text.size() && text[pos] == ':') {
      c.second = digits(text, pos + 1, 2, "second");
      pos += 3;
      if (pos < text.size() && (text[pos] == '.' || text[pos] == ',')) {
        std::size_t end = pos + 1;
        while (end < text.size() && std::isdigit(static_cast<unsigned char>(text[end]))) ++end;
        if (end == pos + 1) throw std::invalid_argument("expected digits after the decimal mark");
        std::string frac = "0." + std::string(text.substr(pos + 1, end - pos - 1));
        c.second += std::stod(frac);
        pos = end;
      }
    }
    std::string_view zone = text.substr(pos);
    while (!zone.empty() && zone.front() == ' ') zone.remove_prefix(1);
    if (zone.empty()) {
      throw std::invalid_argument(
          "no time scale: append 'Z' (UTC), an offset like '+02:00', or ' GPST'");
    }
    if (zone == "Z" || zone == "z" || zone == "UTC") return to_gps_time(c, TimeScale::UTC);
    if (zone == "GPST" || zone == "GPS") return to_gps_time(c, TimeScale::GPST);
    if (zone == "GST" || zone == "GAL") return to_gps_time(c, TimeScale::GST);
    if (zone == "BDT") return to_gps_time(c, TimeScale::BDT);
    if (zone == "TAI") return to_gps_time(c, TimeScale::TAI);
    if (zone.front() == '+' || zone.front() == '-') {
      const int sign = zone.front() == '+' ? 1 : -1;
      const int oh = digits(zone, 1, 2, "offset hours");
      int om = 0;
      if (zone.size() == 6 && zone[3] == ':') {
        om = digits(zone, 4, 2, "offset minutes");
      } else if (zone.size() == 5) {
        om = digits(zone, 3, 2, "offset minutes");
      } else if (zone.size() != 3) {
        throw std::invalid_argument("bad UTC offset '" + std::string(zone) + "'");
      }
      if (oh > 14 || om > 59) throw std::invalid_argument("UTC offset out of range");
      // Local time = UTC + offset: parse as if UTC, then subtract the offset.
      const GpsTime as_utc = to_gps_time(c, TimeScale::UTC);
      return as_utc - sign * (oh * 3600.0 + om * 60.0);
    }
    throw std::invalid_argument("unknown time scale designator '" + std::string(zone) + "'");
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("bad ISO 8601 time '" + original + "': " + e.what());
  } catch (const std::out_of_range& e) {
    throw std::invalid_argument("bad ISO 8601 time '" + original + "': " + e.what());
  }
}

}  // namespace canyon::geo
