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
#include <set>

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

// GDALWarp reads every source pixel of the area at the overview it picks (-ovr AUTO, its
// default: the coarsest overview still as fine as the output), however coarse the output: a
// DEM declaring 200,000^2 pixels of a few millimetres over the area would be read whole. Above
// this many (a 20,000^2 window, 1.6 GB of Float32) the DEM is refused with the ways out.
constexpr double kMaxSourcePixels = 4e8;

// The source pixels the warp reads for nodes `node_step_m` apart over an area of
// `width_m` x `height_m`, and the pixel size at the level it reads them from.
struct SourceRead {
  double pixels = 0, step_m = 1;
};
SourceRead source_read(GDALDataset& ds, double width_m, double height_m, double node_step_m) {
  const double native = native_step_m(ds);
  double factor = 1;
  if (GDALRasterBand* band = ds.GetRasterCount() > 0 ? ds.GetRasterBand(1) : nullptr) {
    for (int k = 0; k < band->GetOverviewCount(); ++k) {
      GDALRasterBand* ovr = band->GetOverview(k);
      if (!ovr || ovr->GetXSize() <= 0) continue;
      const double f = static_cast<double>(ds.GetRasterXSize()) / ovr->GetXSize();
      if (native * f <= node_step_m * 1.001) factor = std::max(factor, f);
    }
  }
  const double step = native * factor;
  const double wx = std::min(width_m / step, static_cast<double>(ds.GetRasterXSize()) / factor);
  const double wy = std::min(height_m / step, static_cast<double>(ds.GetRasterYSize()) / factor);
  return {std::max(0.0, wx) * std::max(0.0, wy), step};
}

// The DEM's nodes in the model CRS: nx x ny, `step` apart from (x0, y0), rows south to north.
struct Nodes {
  double x0 = 0, y0 = 0, step = 1;
  int nx = 0, ny = 0;
  std::size_t size() const { return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny); }
};

// A VRT's raw bands (VRTRawRasterBand) read any local file as pixels: not for a DEM given on
// a command line or in a job (GDAL 3.6 has no switch to disable them; later GDALs have
// GDAL_VRT_ENABLE_RAWRASTERBAND). Refused in the DEM and in every VRT it reads through, to a
// depth of 8 (GDAL's own limit on nested VRTs is lower), naming the VRT that has them.
void refuse_raw_bands(GDALDataset& ds, const std::string& path, int depth,
                      std::set<std::string>& seen) {
  if (!ds.GetDriver() || std::string(ds.GetDriver()->GetDescription()) != "VRT") return;
  const CPLStringList files(ds.GetFileList());
  for (int k = 0; k < files.size(); ++k) {
    const std::string file = files[k];
    if (!seen.insert(file).second) continue;
    std::ifstream in(file);
    std::string head(1024, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(in.gcount()));
    if (head.find("<VRTDataset") == std::string::npos) continue;  // a source, not a VRT
    in.clear();  // a VRT shorter than the head hit its end
    in.seekg(0);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text.find("VRTRawRasterBand") != std::string::npos)
      throw InputError(path, 0,
                       "a VRT with raw raster bands (VRTRawRasterBand: any file read as pixels)" +
                           (file == path ? std::string() : " in " + file) + ": refused as a DEM");
    if (k == 0 || depth >= 8) continue;  // (the first file is the dataset's own)
    Dataset nested(static_cast<GDALDataset*>(
        GDALOpenEx(file.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr)));
    if (nested) refuse_raw_bands(*nested, path, depth + 1, seen);
  }
}

// The DEM file, refused with a reason when it is no raster, has no CRS, or is a VRT with raw
// bands.
Dataset open_dem(const std::string& path) {
  CPLErrorReset();
  Dataset src(static_cast<GDALDataset*>(
      GDALOpenEx(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr)));
  if (!src) {
    const std::string msg = CPLGetLastErrorMsg();
    throw InputError(path, 0, "not a raster GDAL can read" + (msg.empty() ? "" : ": " + msg));
  }
  std::set<std::string> seen;
  refuse_raw_bands(*src, path, 0, seen);
  if (!src->GetSpatialRef())
    throw InputError(path, 0, "the DEM has no CRS (give it a .prj or an EPSG code)");
  return src;
}

// The DEM warped (bilinear) into the model CRS, one pixel per node: pixel-is-area output whose
// pixel centres are the nodes; nodata -3.4e38.
Dataset warp_to_nodes(GDALDataset& src, const std::string& path, const geo::Crs& crs,
                      const Nodes& g) {
  char* wkt = nullptr;
  crs.ogr().exportToWkt(&wkt);
  const std::string target_wkt = wkt ? wkt : "";
  CPLFree(wkt);
  CPLStringList args;
  for (const std::string& a :
       {std::string("-of"), std::string("MEM"), std::string("-t_srs"), target_wkt,
        std::string("-te"), std::to_string(g.x0 - g.step / 2), std::to_string(g.y0 - g.step / 2),
        std::to_string(g.x0 + (g.nx - 0.5) * g.step), std::to_string(g.y0 + (g.ny - 0.5) * g.step),
        std::string("-ts"), std::to_string(g.nx), std::to_string(g.ny), std::string("-r"),
        std::string("bilinear"), std::string("-ot"), std::string("Float32"),
        std::string("-dstnodata"), std::string("-3.4e38")})
    args.AddString(a.c_str());
  GDALWarpAppOptions* wo = GDALWarpAppOptionsNew(args.List(), nullptr);
  GDALDatasetH in = &src;
  int usage_error = 0;
  Dataset warped(GDALDataset::FromHandle(GDALWarp("", nullptr, 1, &in, wo, &usage_error)));
  GDALWarpAppOptionsFree(wo);
  if (!warped) {
    throw InputError(
        path, 0,
        std::string("cannot reproject the DEM into the model's CRS: ") + CPLGetLastErrorMsg());
  }
  return warped;
}

bool has_value(float v) {
  return v > -1e38f && std::isfinite(v);
}

// The warped band as node elevations (south row first), its holes up to 100 m filled; returns
// how many nodes were filled. Refuses a DEM that misses the area, holes that stay, and values
// that are no ground.
long read_elevations(GDALRasterBand& band, const std::string& path, const geo::Crs& crs,
                     const Nodes& g, double x0, double y0, double x1, double y1,
                     std::vector<float>& z) {
  z.assign(g.size(), 0.0f);
  std::vector<float> rows(z.size());
  const auto read = [&](const char* what) {
    if (band.RasterIO(GF_Read, 0, 0, g.nx, g.ny, rows.data(), g.nx, g.ny, GDT_Float32, 0, 0) !=
        CE_None)
      throw InputError(path, 0, std::string(what) + CPLGetLastErrorMsg());
  };
  // Nodata first: none at all means the DEM does not reach the area.
  read("cannot read the reprojected DEM: ");
  long missing = 0;
  for (float v : rows) missing += !has_value(v);
  if (missing == static_cast<long>(z.size())) {
    throw InputError(path, 0,
                     "the DEM does not cover the area (x " + std::to_string(x0) + " .. " +
                         std::to_string(x1) + ", y " + std::to_string(y0) + " .. " +
                         std::to_string(y1) + " in " + crs.name() + ")");
  }
  if (missing) {
    // Holes (and the area's edges the DEM misses) filled from up to 100 m around; what stays
    // empty is refused.
    const double max_dist = std::max(2.0, 100.0 / g.step);
    if (GDALFillNodata(&band, nullptr, max_dist, 0, 0, nullptr, nullptr, nullptr) != CE_None)
      throw InputError(path, 0,
                       std::string("cannot fill the DEM's holes: ") + CPLGetLastErrorMsg());
    read("cannot read the filled DEM: ");
  }
  long still = 0;
  double mx0 = 1e300, my0 = 1e300, mx1 = -1e300, my1 = -1e300;  // what stays empty
  for (int r = 0; r < g.ny; ++r) {  // raster rows run north to south; the grid's south-north
    for (int i = 0; i < g.nx; ++i) {
      const float v = rows[static_cast<std::size_t>(r) * g.nx + i];
      const int j = g.ny - 1 - r;
      if (!has_value(v)) {
        ++still;
        const double x = g.x0 + i * g.step, y = g.y0 + j * g.step;
        mx0 = std::min(mx0, x), mx1 = std::max(mx1, x), my0 = std::min(my0, y),
        my1 = std::max(my1, y);
      }
      z[static_cast<std::size_t>(j) * g.nx + i] = v;
    }
  }
  if (still) {
    char where[200];
    std::snprintf(where, sizeof where, "x %.1f .. %.1f, y %.1f .. %.1f", mx0, mx1, my0, my1);
    throw InputError(path, 0,
                     std::to_string(still) + " nodes of the area have no elevation within " +
                         where + " (" + crs.name() +
                         "): the DEM does not cover them, or its nodata holes there are wider "
                         "than 100 m (smaller holes are filled): refused");
  }
  // Ground elevations lie between the Dead Sea shore (-430 m) and Everest (8,849 m); a value
  // beyond [-500, 9000] m is a wrong unit, a wrong nodata or a damaged file, not ground.
  constexpr float kLowest = -500.0f, kHighest = 9000.0f;
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const float v = z[static_cast<std::size_t>(j) * g.nx + i];
      if (v >= kLowest && v <= kHighest) continue;
      char what[240];
      std::snprintf(what, sizeof what,
                    "an elevation of %g m at x %.1f, y %.1f (%s) is no ground (outside -500 .. "
                    "9000 m): a wrong unit or nodata value, or a damaged file: refused",
                    static_cast<double>(v), g.x0 + i * g.step, g.y0 + j * g.step,
                    crs.name().c_str());
      throw InputError(path, 0, what);
    }
  }
  return missing;
}

// Heights from the DEM's vertical reference into the model's: h = H + N (ellipsoidal to
// orthometric subtracts N). N is evaluated every 16 nodes and interpolated bilinearly between:
// it changes by centimetres per km (EGM96's 15' grid is itself ~28 km), so this differs from
// per-node values by well under a millimetre.
void convert_vertical(const TerrainOptions& o, const geo::Crs& crs, const Nodes& g,
                      std::vector<float>& z) {
  std::unique_ptr<geo::Geoid> geoid;
  try {
    geoid = std::make_unique<geo::Geoid>(o.geoid);
  } catch (const std::runtime_error& e) {
    throw InputError(o.dem, 0, e.what());
  }
  const geo::CoordinateTransform to_wgs(crs, geo::Crs::wgs84());
  const double sign = o.dem_vertical == VerticalReference::Ellipsoidal ? -1.0 : 1.0;
  constexpr int kEvery = 16;
  const int lx = (g.nx - 1 + kEvery - 1) / kEvery + 1, ly = (g.ny - 1 + kEvery - 1) / kEvery + 1;
  std::vector<double> n(static_cast<std::size_t>(lx) * static_cast<std::size_t>(ly));
  for (int b = 0; b < ly; ++b) {
    for (int a = 0; a < lx; ++a) {
      const geo::XY ll = to_wgs.apply({g.x0 + a * kEvery * g.step, g.y0 + b * kEvery * g.step});
      n[static_cast<std::size_t>(b) * lx + a] = geoid->undulation(ll.x, ll.y);
    }
  }
  const auto at = [&](int p, int q) { return n[static_cast<std::size_t>(q) * lx + p]; };
  for (int j = 0; j < g.ny; ++j) {
    const int b = std::min(j / kEvery, ly - 2);
    const double v = static_cast<double>(j - b * kEvery) / kEvery;
    for (int i = 0; i < g.nx; ++i) {
      const int a = std::min(i / kEvery, lx - 2);
      const double u = static_cast<double>(i - a * kEvery) / kEvery;
      const double und = (1 - u) * (1 - v) * at(a, b) + u * (1 - v) * at(a + 1, b) +
                         (1 - u) * v * at(a, b + 1) + u * v * at(a + 1, b + 1);
      z[static_cast<std::size_t>(j) * g.nx + i] += static_cast<float>(sign * und);
    }
  }
}

}  // namespace

Terrain Terrain::from_dem(const TerrainOptions& o, const geo::Crs& crs, double x0, double y0,
                          double x1, double y1) {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
  const Dataset src = open_dem(o.dem);
  // At most 4000 x 4000 nodes (64 MB): a 1 m step up to 4 km across, coarser beyond (stated
  // in `description`).
  const double span = std::max(x1 - x0, y1 - y0);
  Nodes g;
  g.step = std::max(o.step_m > 0 ? o.step_m : std::max(0.5, native_step_m(*src)), span / 4000.0);
  // Nodes on a grid of `step` covering the area (one node beyond each edge).
  g.nx = std::max(2, static_cast<int>(std::ceil((x1 - x0) / g.step)) + 3);
  g.ny = std::max(2, static_cast<int>(std::ceil((y1 - y0) / g.step)) + 3);
  g.x0 = x0 - g.step, g.y0 = y0 - g.step;
  const SourceRead read = source_read(*src, g.nx * g.step, g.ny * g.step, g.step);
  if (read.pixels > kMaxSourcePixels) {
    char text[400];
    std::snprintf(text, sizeof text,
                  "about %.3g pixels of %.3g m over the area, more than the %.0e a DEM may give "
                  "a %.3g m terrain grid: give the DEM overviews (gdaladdo -r average FILE) or "
                  "resample it to about %.3g m (gdalwarp -tr)",
                  read.pixels, read.step_m, kMaxSourcePixels, g.step, g.step);
    throw InputError(o.dem, 0, text);
  }
  const Dataset warped = warp_to_nodes(*src, o.dem, crs, g);
  std::vector<float> z;
  const long filled = read_elevations(*warped->GetRasterBand(1), o.dem, crs, g, x0, y0, x1, y1, z);
  std::string description = o.dem + " (" + to_string(o.dem_vertical) + ", resampled at " +
                            std::to_string(g.step).substr(0, 5) + " m)";
  if (o.dem_vertical != o.model_vertical) {
    convert_vertical(o, crs, g, z);
    description += " converted to " + std::string(to_string(o.model_vertical)) + " with " + o.geoid;
  }
  return terrain_from_grid(GroundSource::Dem, description, g.x0, g.y0, g.step, g.nx, g.ny,
                           std::move(z), filled);
}

}  // namespace canyon::city
