#pragma once
// Google Earth / GNSS-RUMS building KML (through GDAL's LIBKML or KML driver): a building is an
// extruded closed LineString ring or Polygon (or a MultiGeometry of them) whose altitude is its
// roof, above mean sea level (altitudeMode absolute) or above the ground (relativeToGround).

#include <memory>
#include <string>

class OGRGeometry;
class OGRFeature;

namespace canyon::city::detail {

enum class KmlAltitude { Absolute, RelativeToGround, Clamped };

struct KmlOutline {
  std::unique_ptr<OGRGeometry> polygons;  // the rings as (Multi)Polygon; null when rejected
  KmlAltitude altitude = KmlAltitude::Clamped;
  std::string rejection;  // why not a building (empty when accepted)
  std::string repairs;    // what was changed to accept it (empty: nothing)
};

// `altitude_mode_field` / `extrude_field`: the feature's fields of those names (-1: the driver
// has none, as GDAL's plain KML driver: then absolute is assumed when the rings have a Z).
KmlOutline kml_outline(OGRFeature& feature, int altitude_mode_field, int extrude_field);

bool is_kml_driver(const char* driver_name);

}  // namespace canyon::city::detail
