#pragma once
// Satellite identifiers in RINEX 3 notation ("G05", "R12", "E11", "C07", "J02", "I03", "S28").

#include <compare>
#include <optional>
#include <string>
#include <string_view>

#include "canyon/geo/time.hpp"

namespace canyon::gnss {

enum class System : char {
  GPS = 'G',
  GLONASS = 'R',
  Galileo = 'E',
  BeiDou = 'C',
  QZSS = 'J',
  IRNSS = 'I',
  SBAS = 'S',
};

std::optional<System> system_from_letter(char letter);
std::string_view system_name(System system);
// The time scale a system's navigation messages (and RINEX epochs) are expressed in.
geo::TimeScale time_scale(System system);
// Sort rank: G, R, E, C, J, I, S.
int system_rank(System system);

struct SatelliteId {
  System system = System::GPS;
  int prn = 0;  // RINEX 3 number: SBAS PRN minus 100, QZSS PRN minus 192

  std::string to_string() const;
  // Accepts "G05", "G5", "G 5". Returns nullopt for anything else.
  static std::optional<SatelliteId> parse(std::string_view text);

  friend bool operator==(const SatelliteId&, const SatelliteId&) = default;
  friend std::strong_ordering operator<=>(const SatelliteId& a, const SatelliteId& b) {
    if (auto c = system_rank(a.system) <=> system_rank(b.system); c != 0) return c;
    return a.prn <=> b.prn;
  }
};

}  // namespace canyon::gnss
