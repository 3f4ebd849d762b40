#pragma once
// GeoPackage geometry blobs (GeoPackage 1.3, clause 2.1.3): "GP" header with envelope + WKB.
#include <string>

namespace canyon::store {
// Axis-aligned rectangle as a little-endian GeoPackage Polygon blob in `srs_id`.
std::string gpkg_rectangle(int srs_id, double x_min, double y_min, double x_max, double y_max);
}  // namespace canyon::store
