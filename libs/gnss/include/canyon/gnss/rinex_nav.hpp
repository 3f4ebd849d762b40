#pragma once
// RINEX navigation file reader: versions 2.x (GPS 'N', GLONASS 'G', SBAS 'H'), 3.0x
// (single-system or mixed 'M') and 4.00-4.02 (records "> EPH|STO|EOP|ION ..."), plain or
// gzip-compressed. RINEX 4 EPH records of the legacy messages (GPS/QZSS/NavIC LNAV, Galileo
// INAV/FNAV, BeiDou D1/D2, GLONASS FDMA, SBAS) and of the civil ones (GPS/QZSS CNAV and CNV2,
// BeiDou CNV1-3 of MEO and IGSO satellites) become ephemerides; NavIC L1NV, B-CNAV records of
// GEO satellites and STO/EOP/ION records are read and counted in `skipped`. Every
// malformed line is an InputError naming the file, the line and the problem; nothing is returned
// from a bad file.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "canyon/gnss/atmosphere.hpp"
#include "canyon/gnss/ephemeris.hpp"

namespace canyon::gnss {

struct RinexNavFile {
  std::string path;
  double version = 0;
  char system = 'G';      // 'G', 'R', 'E', 'C', 'J', 'I', 'S' or 'M' (mixed)
  int leap_seconds = -1;  // from the header, -1 when absent
  std::vector<Ephemeris> records;
  // The GPS Klobuchar coefficients of the header (RINEX 2 ION ALPHA/BETA; RINEX 3 IONOSPHERIC
  // CORR GPSA/GPSB), when given.
  std::optional<KlobucharCoefficients> gps_klobuchar;
  // RINEX 4 EPH records turned into ephemerides, by system and message ("EPH G LNAV", ...).
  std::map<std::string, int> used;
  // RINEX 4 records read but not used, by kind ("EPH I L1NV", "STO LNAV", "ION LNAV", ...).
  std::map<std::string, int> skipped;
};

RinexNavFile read_rinex_nav(const std::string& path);

}  // namespace canyon::gnss
