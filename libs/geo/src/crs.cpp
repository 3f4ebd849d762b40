#include "canyon/geo/crs.hpp"

#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "canyon/geo/gis_open.hpp"

namespace canyon::geo {
namespace {
std::shared_ptr<OGRSpatialReference> make_srs() {
  auto srs = std::make_shared<OGRSpatialReference>();
  srs->SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return srs;
}
}  // namespace

Crs Crs::from_user_input(std::string_view definition) {
  auto srs = make_srs();
  const std::string text(definition);
  if (text.empty() || srs->SetFromUserInput(text.c_str()) != OGRERR_NONE) {
    throw std::invalid_argument("unknown or invalid CRS '" + text + "'");
  }
  srs->SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return Crs(std::move(srs));
}

Crs Crs::from_epsg(int code) {
  auto srs = make_srs();
  if (srs->importFromEPSG(code) != OGRERR_NONE) {
    throw std::invalid_argument("unknown EPSG code " + std::to_string(code));
  }
  srs->SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return Crs(std::move(srs));
}

Crs Crs::wgs84() {
  return from_epsg(4326);
}

std::optional<Crs> Crs::of_dataset(const std::string& path, const std::string& layer) {
  const auto close = [](GDALDataset* d) { GDALClose(d); };  // as open_gis_readonly asks
  std::unique_ptr<GDALDataset, decltype(close)> ds(
      open_gis_readonly(path, GDAL_OF_RASTER | GDAL_OF_VECTOR), close);
  if (!ds) throw std::runtime_error(path + ": cannot open as a GIS dataset");
  const OGRSpatialReference* srs = nullptr;
  if (ds->GetRasterCount() > 0) {
    srs = ds->GetSpatialRef();
  } else {
    OGRLayer* l = layer.empty() ? (ds->GetLayerCount() > 0 ? ds->GetLayer(0) : nullptr)
                                : ds->GetLayerByName(layer.c_str());
    if (!l) throw std::runtime_error(path + ": no layer '" + layer + "'");
    srs = l->GetSpatialRef();
  }
  if (!srs) return std::nullopt;
  auto copy = std::shared_ptr<OGRSpatialReference>(srs->Clone());
  copy->SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return Crs(std::move(copy));
}

bool Crs::is_geographic() const {
  return srs_->IsGeographic() != 0;
}
bool Crs::is_projected() const {
  return srs_->IsProjected() != 0;
}

std::string Crs::name() const {
  const char* n = srs_->GetName();
  return n ? n : "";
}

std::optional<int> Crs::epsg() const {
  const char* node = is_projected() ? "PROJCS" : (is_geographic() ? "GEOGCS" : nullptr);
  const char* auth = srs_->GetAuthorityName(node);
  const char* code = srs_->GetAuthorityCode(node);
  if (auth && code && std::string(auth) == "EPSG") return std::stoi(code);
  return std::nullopt;
}

std::string Crs::to_wkt() const {
  char* wkt = nullptr;
  const char* options[] = {"FORMAT=WKT2_2019", nullptr};
  srs_->exportToWkt(&wkt, options);
  std::string out = wkt ? wkt : "";
  CPLFree(wkt);
  return out;
}

double Crs::linear_unit_m() const {
  return srs_->GetLinearUnits(nullptr);
}

CoordinateTransform::CoordinateTransform(const Crs& from, const Crs& to)
    : transform_(OGRCreateCoordinateTransformation(&from.ogr(), &to.ogr())) {
  if (!transform_) {
    throw std::invalid_argument("no transformation from '" + from.name() + "' to '" + to.name() +
                                "'");
  }
}
CoordinateTransform::~CoordinateTransform() = default;
CoordinateTransform::CoordinateTransform(CoordinateTransform&&) noexcept = default;
CoordinateTransform& CoordinateTransform::operator=(CoordinateTransform&&) noexcept = default;

XY CoordinateTransform::apply(XY p) const {
  double x = p.x, y = p.y;
  if (!transform_->Transform(1, &x, &y)) {
    throw std::runtime_error("coordinate transformation failed for (" + std::to_string(p.x) + ", " +
                             std::to_string(p.y) + ")");
  }
  return {x, y};
}

void CoordinateTransform::apply(std::vector<XY>& points) const {
  for (auto& p : points) p = apply(p);
}

int utm_epsg_for(double lon_deg, double lat_deg) {
  if (!(std::abs(lat_deg) <= 84.0) || !std::isfinite(lon_deg)) {
    throw std::invalid_argument("latitude " + std::to_string(lat_deg) +
                                " is outside the UTM range (use a polar stereographic CRS)");
  }
  double lon = std::fmod(lon_deg + 180.0, 360.0);
  if (lon < 0) lon += 360.0;
  int zone = static_cast<int>(std::floor(lon / 6.0)) + 1;
  if (zone > 60) zone = 60;
  // Band V exception: south-west Norway uses zone 32 from 3 degrees E.
  if (lat_deg >= 56.0 && lat_deg < 64.0 && lon_deg >= 3.0 && lon_deg < 12.0) zone = 32;
  // Band X exceptions around Svalbard: zones 31, 33, 35, 37 only.
  if (lat_deg >= 72.0 && lat_deg <= 84.0) {
    if (lon_deg >= 0.0 && lon_deg < 9.0)
      zone = 31;
    else if (lon_deg >= 9.0 && lon_deg < 21.0)
      zone = 33;
    else if (lon_deg >= 21.0 && lon_deg < 33.0)
      zone = 35;
    else if (lon_deg >= 33.0 && lon_deg < 42.0)
      zone = 37;
  }
  return (lat_deg >= 0 ? 32600 : 32700) + zone;
}

Crs utm_for_area(double lon_min, double lat_min, double lon_max, double lat_max) {
  if (lon_min > lon_max || lat_min > lat_max) {
    throw std::invalid_argument("area bounds are inverted (min > max)");
  }
  return Crs::from_epsg(utm_epsg_for(0.5 * (lon_min + lon_max), 0.5 * (lat_min + lat_max)));
}

}  // namespace canyon::geo
