#pragma once
// Loading a city model from OGR sources (GeoJSON, GeoPackage, Shapefile, CityGML LoD1 through
// GDAL's GML driver, ...): heights, repair, de-duplication, reprojection to one metric CRS.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "canyon/city/building.hpp"
#include "canyon/city/terrain.hpp"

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
  // The ground (terrain.hpp): a DEM if given, else a TIN through the base vertices of sources
  // with base elevations, else flat.
  TerrainOptions terrain;
  // A structure whose base is this much above the highest ground under it is raised (a deck,
  // an overhang); below that it stands on the ground and reaches down to its lowest point.
  double raised_threshold_m = 2.5;
  // Column decomposition of LoD2 solids (solid_columns.hpp): horizontal and vertical steps.
  double solid_step_m = 1.0;
  double solid_dz_m = 0.25;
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
  std::size_t standing = 0, raised = 0;  // of the buildings (parts)
  std::size_t solid_columns = 0;         // parts from LoD2 solids' column decomposition
  std::size_t non_polygon_ignored = 0;
  std::size_t no_height_skipped = 0;
  std::size_t duplicates_dropped = 0;
  std::size_t invalid_skipped = 0;
  std::size_t underground_skipped = 0;  // OSM layer < 0
  std::vector<LoadIssue> repaired;      // repaired and kept
  std::vector<LoadIssue> dropped;       // skipped (no height, invalid, duplicate)
};

// A decomposed LoD2 solid's faces as the source gave them (model CRS; outer rings without the
// closing vertex): the reference engine traces these instead of the solid's columns.
struct SolidFaces {
  std::string id;
  std::vector<std::vector<std::array<double, 3>>> faces;
};

struct CityModel {
  geo::Crs crs = geo::Crs::wgs84();
  std::vector<Building> buildings;
  std::shared_ptr<const std::vector<SolidFaces>> solids =
      std::make_shared<const std::vector<SolidFaces>>();
  // The ground under the buildings (flat when the sources give no elevations and no DEM).
  std::shared_ptr<const Terrain> terrain = std::make_shared<const Terrain>(Terrain::flat(0));
  // The lowest ground elevation of the area: the reference of flat layers and scene frames.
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
