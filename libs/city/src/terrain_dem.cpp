// A DEM as the model's ground: GDAL warps it into the model CRS over the area (bilinear), fills
// small nodata holes, and PROJ converts its heights into the model's vertical reference.
#include <gdal_alg.h>
#include <gdal_priv.h>
#include <gdal_utils.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <mutex>

#include "canyon/city/terrain.hpp"
#include "canyon/core/error.hpp"
#include "canyon/geo/geoid.hpp"

namespace canyon::city {
namespace {

struct Closer {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};
using Dataset = std::unique_ptr<GDALDataset, Closer>;

// Pixel size of `ds` in metres (a geographic DEM's degrees at its centre latitude).
double native_step_m(GDALDataset& ds) {
  double gt[6];
  if (ds.GetGeoTransform(gt) != CE_None) return 1;
  double step = std::abs(gt[1]);
  const OGRSpatialReference* srs = ds.GetSpatialRef();
  if (srs && srs->IsGeographic()) {
    const double lat = gt[3] + gt[5] * ds.GetRasterYSize() / 2.0;
    step *= 111320.0 * std::cos(lat * M_PI / 180.0);
  }
  return step;
}

}  // namespace

Terrain Terrain::from_dem(const TerrainOptions& o, const geo::Crs& crs, double x0, double y0,
                          double x1, double y1) {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
  CPLErrorReset();
  Dataset src(static_cast<GDALDataset*>(
      GDALOpenEx(o.dem.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr)));
  if (!src) {
    const std::string msg = CPLGetLastErrorMsg();
    throw InputError(o.dem, 0, "not a raster GDAL can read" + (msg.empty() ? "" : ": " + msg));
  }
  // A VRT's raw bands (VRTRawRasterBand) read any local file as pixels: not for a DEM given on
  // a command line or in a job (GDAL 3.6 has no switch to disable them; later GDALs have
  // GDAL_VRT_ENABLE_RAWRASTERBAND).
  if (src->GetDriver() && std::string(src->GetDriver()->GetDescription()) == "VRT") {
    std::ifstream in(o.dem);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text.find("VRTRawRasterBand") != std::string::npos)
      throw InputError(o.dem, 0,
                       "a VRT with raw raster bands (VRTRawRasterBand: any file read as "
                       "pixels): refused as a DEM");
  }
  if (!src->GetSpatialRef())
    throw InputError(o.dem, 0, "the DEM has no CRS (give it a .prj or an EPSG code)");
  // At most 4000 x 4000 nodes (64 MB): a 1 m step up to 4 km across, coarser beyond (stated
  // in `description`).
  const double span = std::max(x1 - x0, y1 - y0);
  const double step =
      std::max(o.step_m > 0 ? o.step_m : std::max(0.5, native_step_m(*src)), span / 4000.0);
  // Nodes on a grid of `step` covering the area (one node beyond each edge).
  const int nx = std::max(2, static_cast<int>(std::ceil((x1 - x0) / step)) + 3);
  const int ny = std::max(2, static_cast<int>(std::ceil((y1 - y0) / step)) + 3);
  const double gx0 = x0 - step, gy0 = y0 - step;
  char* wkt = nullptr;
  crs.ogr().exportToWkt(&wkt);
  const std::string target_wkt = wkt ? wkt : "";
  CPLFree(wkt);
  // Pixel-is-area output whose pixel centres are the nodes.
  CPLStringList args;
  for (const std::string& a :
       {std::string("-of"), std::string("MEM"), std::string("-t_srs"), target_wkt,
        std::string("-te"), std::to_string(gx0 - step / 2), std::to_string(gy0 - step / 2),
        std::to_string(gx0 + (nx - 0.5) * step), std::to_string(gy0 + (ny - 0.5) * step),
        std::string("-ts"), std::to_string(nx), std::to_string(ny), std::string("-r"),
        std::string("bilinear"), std::string("-ot"), std::string("Float32"),
        std::string("-dstnodata"), std::string("-3.4e38")})
    args.AddString(a.c_str());
  GDALWarpAppOptions* wo = GDALWarpAppOptionsNew(args.List(), nullptr);
  GDALDatasetH in = src.get();
  int usage_error = 0;
  Dataset warped(GDALDataset::FromHandle(GDALWarp("", nullptr, 1, &in, wo, &usage_error)));
  GDALWarpAppOptionsFree(wo);
  if (!warped) {
    throw InputError(
        o.dem, 0,
        std::string("cannot reproject the DEM into the model's CRS: ") + CPLGetLastErrorMsg());
  }
  GDALRasterBand* band = warped->GetRasterBand(1);
  std::vector<float> z(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
  // Nodata first: none at all means the DEM does not reach the area.
  long missing = 0;
  {
    std::vector<float> rows(z.size());
    if (band->RasterIO(GF_Read, 0, 0, nx, ny, rows.data(), nx, ny, GDT_Float32, 0, 0) != CE_None)
      throw InputError(o.dem, 0,
                       std::string("cannot read the reprojected DEM: ") + CPLGetLastErrorMsg());
    for (float v : rows) missing += !(v > -1e38f && std::isfinite(v));
  }
  if (missing == static_cast<long>(z.size())) {
    throw InputError(o.dem, 0,
                     "the DEM does not cover the area (x " + std::to_string(x0) + " .. " +
                         std::to_string(x1) + ", y " + std::to_string(y0) + " .. " +
                         std::to_string(y1) + " in " + crs.name() + ")");
  }
  long filled = 0;
  if (missing) {
    // Holes (and the area's edges the DEM misses) filled from up to 100 m around; what stays
    // empty is refused.
    const double max_dist = std::max(2.0, 100.0 / step);
    if (GDALFillNodata(band, nullptr, max_dist, 0, 0, nullptr, nullptr, nullptr) != CE_None)
      throw InputError(o.dem, 0,
                       std::string("cannot fill the DEM's holes: ") + CPLGetLastErrorMsg());
    filled = missing;
  }
  std::vector<float> rows(z.size());
  if (band->RasterIO(GF_Read, 0, 0, nx, ny, rows.data(), nx, ny, GDT_Float32, 0, 0) != CE_None)
    throw InputError(o.dem, 0, std::string("cannot read the filled DEM: ") + CPLGetLastErrorMsg());
  long still = 0;
  double mx0 = 1e300, my0 = 1e300, mx1 = -1e300, my1 = -1e300;  // what stays empty
  for (int r = 0; r < ny; ++r) {  // raster rows run north to south; the grid's rows south-north
    for (int i = 0; i < nx; ++i) {
      const float v = rows[static_cast<std::size_t>(r) * nx + i];
      const int j = ny - 1 - r;
      if (!(v > -1e38f && std::isfinite(v))) {
        ++still;
        const double x = gx0 + i * step, y = gy0 + j * step;
        mx0 = std::min(mx0, x), mx1 = std::max(mx1, x), my0 = std::min(my0, y),
        my1 = std::max(my1, y);
      }
      z[static_cast<std::size_t>(j) * nx + i] = v;
    }
  }
  // Ground elevations lie between the Dead Sea shore (-430 m) and Everest (8,849 m); a value
  // beyond [-500, 9000] m is a wrong unit, a wrong nodata or a damaged file, not ground.
  constexpr float kLowest = -500.0f, kHighest = 9000.0f;
  for (int j = 0; j < ny && !still; ++j) {
    for (int i = 0; i < nx; ++i) {
      const float v = z[static_cast<std::size_t>(j) * nx + i];
      if (v >= kLowest && v <= kHighest) continue;
      char what[240];
      std::snprintf(what, sizeof what,
                    "an elevation of %g m at x %.1f, y %.1f (%s) is no ground (outside -500 .. "
                    "9000 m): a wrong unit or nodata value, or a damaged file: refused",
                    static_cast<double>(v), gx0 + i * step, gy0 + j * step, crs.name().c_str());
      throw InputError(o.dem, 0, what);
    }
  }
  if (still) {
    char where[200];
    std::snprintf(where, sizeof where, "x %.1f .. %.1f, y %.1f .. %.1f", mx0, mx1, my0, my1);
    throw InputError(o.dem, 0,
                     std::to_string(still) + " nodes of the area have no elevation within " +
                         where + " (" + crs.name() +
                         "): the DEM does not cover them, or its nodata holes there are wider "
                         "than 100 m (smaller holes are filled): refused");
  }
  std::string description = o.dem + " (" + to_string(o.dem_vertical) + ", resampled at " +
                            std::to_string(step).substr(0, 5) + " m)";
  if (o.dem_vertical != o.model_vertical) {
    std::unique_ptr<geo::Geoid> geoid;
    try {
      geoid = std::make_unique<geo::Geoid>(o.geoid);
    } catch (const std::runtime_error& e) {
      throw InputError(o.dem, 0, e.what());
    }
    const geo::CoordinateTransform to_wgs(crs, geo::Crs::wgs84());
    // h = H + N: ellipsoidal to orthometric subtracts N. N is evaluated every 16 nodes and
    // interpolated bilinearly between: it changes by centimetres per km (EGM96's 15' grid is
    // itself ~28 km), so this differs from per-node values by well under a millimetre.
    const double sign = o.dem_vertical == VerticalReference::Ellipsoidal ? -1.0 : 1.0;
    constexpr int kEvery = 16;
    const int lx = (nx - 1 + kEvery - 1) / kEvery + 1, ly = (ny - 1 + kEvery - 1) / kEvery + 1;
    std::vector<double> n(static_cast<std::size_t>(lx) * static_cast<std::size_t>(ly));
    for (int b = 0; b < ly; ++b) {
      for (int a = 0; a < lx; ++a) {
        const geo::XY ll = to_wgs.apply({gx0 + a * kEvery * step, gy0 + b * kEvery * step});
        n[static_cast<std::size_t>(b) * lx + a] = geoid->undulation(ll.x, ll.y);
      }
    }
    for (int j = 0; j < ny; ++j) {
      const int b = std::min(j / kEvery, ly - 2);
      const double v = static_cast<double>(j - b * kEvery) / kEvery;
      for (int i = 0; i < nx; ++i) {
        const int a = std::min(i / kEvery, lx - 2);
        const double u = static_cast<double>(i - a * kEvery) / kEvery;
        const auto at = [&](int p, int q) { return n[static_cast<std::size_t>(q) * lx + p]; };
        const double und = (1 - u) * (1 - v) * at(a, b) + u * (1 - v) * at(a + 1, b) +
                           (1 - u) * v * at(a, b + 1) + u * v * at(a + 1, b + 1);
        z[static_cast<std::size_t>(j) * nx + i] += static_cast<float>(sign * und);
      }
    }
    description += " converted to " + std::string(to_string(o.model_vertical)) + " with " + o.geoid;
  }
  return terrain_from_grid(GroundSource::Dem, description, gx0, gy0, step, nx, ny, std::move(z),
                           filled);
}

}  // namespace canyon::city
