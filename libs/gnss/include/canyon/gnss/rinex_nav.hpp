#pragma once
// RINEX navigation file reader: versions 2.x (GPS 'N', GLONASS 'G', SBAS 'H') and 3.0x
// (single-system or mixed 'M'), plain or gzip-compressed. Every malformed line is an InputError
// naming the file, the line and the problem; nothing is returned from a bad file.

#include <string>
#include <vector>

#include "canyon/gnss/ephemeris.hpp"

namespace canyon::gnss {

struct RinexNavFile {
  std::string path;
  double version = 0;
  char system = 'G';      // 'G', 'R', 'E', 'C', 'J', 'I', 'S' or 'M' (mixed)
  int leap_seconds = -1;  // from the header, -1 when absent
  std::vector<Ephemeris> records;
};

RinexNavFile read_rinex_nav(const std::string& path);

}  // namespace canyon::gnss
