#pragma once
// SP3 precise orbit reader (versions a-d): satellite positions (and clocks where given) at the
// file's epochs, in the file's time system converted to GPST.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "canyon/geo/ellipsoid.hpp"
#include "canyon/gnss/satellite.hpp"

namespace canyon::gnss {

struct Sp3Sample {
  geo::GpsTime time;
  geo::Ecef position;             // [m], centre of mass, the file's frame (IGSxx)
  std::optional<double> clock_s;  // absent when the file flags it as bad (999999.999999)
};

struct Sp3File {
  std::string path;
  char version = 'c';
  std::string coordinate_frame;  // e.g. "IGS05"
  std::vector<geo::GpsTime> epochs;
  std::map<SatelliteId, std::vector<Sp3Sample>> samples;  // positions flagged bad are omitted
};

Sp3File read_sp3(const std::string& path);

}  // namespace canyon::gnss
