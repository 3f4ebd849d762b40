#pragma once
// Coordinate reference systems through GDAL/OGR (PROJ underneath).
//
// Axis order is fixed explicitly: every Crs made here uses the "traditional GIS order"
// (x = longitude/easting, y = latitude/northing), whatever the authority says. EPSG:4326 is
// officially latitude-first; callers of this API always pass (lon, lat). This is the single place
// that decision is made.

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

class OGRSpatialReference;
class OGRCoordinateTransformation;

namespace canyon::geo {

class Crs {
 public:
  // Accepts anything OGRSpatialReference::SetFromUserInput does: "EPSG:32618", WKT, PROJJSON,
  // PROJ strings. Throws std::invalid_argument naming the input on failure.
  static Crs from_user_input(std::string_view definition);
  static Crs from_epsg(int code);
  static Crs wgs84();  // EPSG:4326, (lon, lat) order

  bool is_geographic() const;
  bool is_projected() const;
  std::string name() const;
  std::optional<int> epsg() const;
  std::string to_wkt() const;  // WKT2_2019
  // Linear unit of a projected CRS in metres per unit (1 for metre CRSs).
  double linear_unit_m() const;

  const OGRSpatialReference& ogr() const { return *srs_; }

  // The CRS a GIS dataset declares: a raster's, or the named (else the first) vector layer's.
  // nullopt when it declares none. Throws std::runtime_error naming the path (and layer) when
  // it cannot be opened or has no such layer.
  static std::optional<Crs> of_dataset(const std::string& path, const std::string& layer = "");

 private:
  explicit Crs(std::shared_ptr<OGRSpatialReference> srs) : srs_(std::move(srs)) {}
  std::shared_ptr<OGRSpatialReference> srs_;  // immutable after construction
};

struct XY {
  double x = 0;
  double y = 0;
};

// A transformation between two CRSs. Not thread-safe (OGR's is not): one per thread.
class CoordinateTransform {
 public:
  CoordinateTransform(const Crs& from, const Crs& to);
  ~CoordinateTransform();
  CoordinateTransform(CoordinateTransform&&) noexcept;
  CoordinateTransform& operator=(CoordinateTransform&&) noexcept;

  // Throws std::runtime_error if a point cannot be transformed.
  XY apply(XY point) const;
  void apply(std::vector<XY>& points) const;

 private:
  std::unique_ptr<OGRCoordinateTransformation> transform_;
};

// EPSG code of the WGS 84 / UTM zone containing (lon, lat) in degrees, with the Norway (32V)
// and Svalbard (31X-37X) exceptions. Throws std::invalid_argument outside |lat| <= 84 (UPS).
int utm_epsg_for(double lon_deg, double lat_deg);

// UTM zone for an area given by its geographic bounds: the zone of the centre. Areas much wider
// than a zone (6 degrees) still get one zone; distortion grows towards the edges.
Crs utm_for_area(double lon_min, double lat_min, double lon_max, double lat_max);

}  // namespace canyon::geo
