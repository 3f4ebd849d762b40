#pragma once
// Loading a city model from OGR sources (GeoJSON, GeoPackage, Shapefile, CityGML LoD1 through
// GDAL's GML driver, ...): heights, repair, de-duplication, reprojection to one metric CRS.

#include <optional>
#include <string>
#include <vector>

#include "canyon/city/building.hpp"

namespace canyon::city {

enum class HeightSource {
  Auto,       // geometry Z range if the geometry is 3D with a range, else attribute, else levels
  Attribute,  // the height attribute only (then building:levels x storey height if allowed)
  Levels,     // building:levels x storey height only
  GeometryZ,  // min/max Z of the geometry only
};

struct LoadOptions {
  // Layers to load from each file; empty = every layer.
  std::vector<std::string> layers;
  // Height attribute; empty = the first present of height, measuredHeight, Height,
  // building:height.
  std::string height_attribute;
  HeightSource height_source = HeightSource::Auto;
  bool levels_fallback = true;  // use building:levels x storey_height when no height
  double storey_height_m = 3.0;
  std::string id_attribute;  // empty = id, @id, gml_id, osm_id, else the FID
  // Target metric CRS; empty = the UTM zone of the first file's extent.
  std::string target_crs;
  // CRS to assume for a layer that has none; empty = such a layer is an error.
  std::string assume_crs;
};

struct LoadIssue {
  std::string file;
  std::string layer;
  long feature = -1;
  std::string id;
  std::string what;
};

struct LoadReport {
  std::size_t features_read = 0;
  std::size_t buildings = 0;
  std::size_t non_polygon_ignored = 0;
  std::size_t no_height_skipped = 0;
  std::size_t duplicates_dropped = 0;
  std::size_t invalid_skipped = 0;
  std::vector<LoadIssue> repaired;  // repaired and kept
  std::vector<LoadIssue> dropped;   // skipped (no height, invalid, duplicate)
};

struct CityModel {
  geo::Crs crs = geo::Crs::wgs84();
  std::vector<Building> buildings;
  // Elevation of the ground datum layers are measured from: the lowest base among buildings
  // whose base comes from geometry Z, else 0.
  double ground_elevation_m = 0;
  LoadReport report;

  struct Extent {
    double min_x, min_y, max_x, max_y;
  };
  Extent extent() const;
};

// Loads and merges every file (e.g. buildings + bridges). Throws InputError naming the file,
// layer and feature for: missing file, unknown layer, empty layer, no CRS, no height source at
// all, nothing loaded.
CityModel load_city(const std::vector<std::string>& files, const LoadOptions& options = {});

}  // namespace canyon::city
