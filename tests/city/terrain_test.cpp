// The ground: the TIN through building bases against analytic surfaces, and DEMs (GeoTIFFs
// written here) against the functions they sample, in another CRS, in another vertical
// reference, with holes, and refused where they cannot serve.
#include "canyon/city/terrain.hpp"

#include <gdal_priv.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "canyon/core/error.hpp"
#include "canyon/geo/crs.hpp"
#include "canyon/geo/geoid.hpp"
#include "test_data.hpp"

using namespace canyon;
using namespace canyon::city;

namespace {

// A GeoTIFF of `f(x, y)` (pixel centres, CRS units) on an nx x ny grid from (x0, y0 top-left)
// with pixel size `px`; `nodata(i, j)` marks pixels written as nodata (-9999).
std::string write_dem(const test::ScratchDir& dir, const std::string& name, const std::string& srs,
                      double x0, double y0, double px, int nx, int ny,
                      const std::function<double(double, double)>& f,
                      const std::function<bool(int, int)>& nodata = {}) {
  GDALAllRegister();
  const std::string path = dir.file(name);
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  GDALDataset* ds = drv->Create(path.c_str(), nx, ny, 1, GDT_Float32, nullptr);
  double gt[6] = {x0, px, 0, y0, 0, -px};
  ds->SetGeoTransform(gt);
  OGRSpatialReference s;
  s.SetFromUserInput(srs.c_str());
  ds->SetSpatialRef(&s);
  GDALRasterBand* band = ds->GetRasterBand(1);
  band->SetNoDataValue(-9999);
  std::vector<float> v(static_cast<std::size_t>(nx) * ny);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const double x = x0 + (i + 0.5) * px, y = y0 - (j + 0.5) * px;
      v[static_cast<std::size_t>(j) * nx + i] =
          nodata && nodata(i, j) ? -9999.0f : static_cast<float>(f(x, y));
    }
  }
  EXPECT_EQ(band->RasterIO(GF_Write, 0, 0, nx, ny, v.data(), nx, ny, GDT_Float32, 0, 0), CE_None);
  GDALClose(ds);
  return path;
}

template <typename F>
std::string error_of(F f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// On a plane a TIN is the plane: linear interpolation of a linear function is exact, and the
// bilinear resampling of a plane is the plane (float storage: 1e-4 m at these elevations).
TEST(Terrain, TinThroughBasesIsExactOnAPlane) {
  const auto plane = [](double x, double y) { return 20.0 + 0.1 * x - 0.03 * y; };
  std::vector<GroundPoint> pts;
  for (double x = 0; x <= 400; x += 37)
    for (double y = 0; y <= 300; y += 29)
      pts.push_back({x + 0.3 * y / 29, y, plane(x + 0.3 * y / 29, y)});
  const Terrain t = Terrain::from_points(pts, 10, 10, 380, 290, 2.0);
  EXPECT_EQ(t.source(), GroundSource::BuildingBases);
  double worst = 0;
  for (double x = 12.3; x < 365; x += 7.1)
    for (double y = 11.7; y < 288; y += 5.3)
      worst = std::max(worst, std::abs(t.at(x, y) - plane(x, y)));
  EXPECT_LT(worst, 1e-4);
}

// On curved ground the TIN errs by about the curvature times the squared spacing. For a
// paraboloid z = (x^2 + y^2) / (2 R) the error of linear interpolation at a point p of a
// triangle is (1 / 2R) sum_i lambda_i |v_i - p|^2, largest at the circumcentre: r^2 / (2R). On
// bases every h metres (right triangles, r = h / sqrt 2) that is h^2 / (4 R) = 0.2 m for
// R = 500 m, h = 20 m, at the hypotenuses' midpoints. The 2 m resampling adds a little near the
// triangles' edges: asserted within 10 % of the bound, and at least half of it (sampled on a
// 3 m lattice, the worst point comes near a midpoint).
TEST(Terrain, TinErrorOnCurvedGroundIsWithinTheCurvatureBound) {
  const double R = 500, h = 20;
  const auto bowl = [&](double x, double y) { return (x * x + y * y) / (2 * R); };
  std::vector<GroundPoint> pts;
  for (double x = -200; x <= 200; x += h)
    for (double y = -200; y <= 200; y += h) pts.push_back({x, y, bowl(x, y)});
  const Terrain t = Terrain::from_points(pts, -180, -180, 180, 180, 2.0);
  double worst = 0;
  for (double x = -170.5; x < 170; x += 3.3)
    for (double y = -170.5; y < 170; y += 3.1)
      worst = std::max(worst, std::abs(t.at(x, y) - bowl(x, y)));
  const double bound = h * h / (4 * R);
  EXPECT_LE(worst, 1.1 * bound);
  EXPECT_GE(worst, 0.5 * bound);
}

// A DEM in geographic coordinates (EPSG:4326) is reprojected into the model's UTM zone: the
// ground at a UTM point is the DEM's function at that point's longitude and latitude. The
// function is linear in lon/lat, which GDAL's bilinear warp reproduces exactly; the 1 m grid
// adds the curvature of a linear lon/lat function seen in UTM (micrometres over 1 m):
// tolerance 5 mm.
TEST(Terrain, DemInAnotherCrsIsReprojected) {
  test::ScratchDir dir;
  const auto f = [](double lon, double lat) {
    return 30.0 + 2000.0 * (lon - 139.70) - 1500.0 * (lat - 35.65);
  };
  const std::string dem =
      write_dem(dir, "geo.tif", "EPSG:4326", 139.69, 35.67, 0.0001, 300, 300, f);
  const geo::Crs utm = geo::Crs::from_epsg(32654);
  const geo::CoordinateTransform to_utm(geo::Crs::wgs84(), utm), to_ll(utm, geo::Crs::wgs84());
  const geo::XY c = to_utm.apply({139.7040, 35.6550});
  TerrainOptions o;
  o.dem = dem;
  o.dem_vertical = o.model_vertical = VerticalReference::Orthometric;
  o.step_m = 1;
  const Terrain t = Terrain::from_dem(o, utm, c.x - 200, c.y - 200, c.x + 200, c.y + 200);
  EXPECT_EQ(t.source(), GroundSource::Dem);
  EXPECT_EQ(t.filled_cells(), 0);
  double worst = 0;
  for (double dx = -190; dx <= 190; dx += 23.7) {
    for (double dy = -190; dy <= 190; dy += 19.1) {
      const geo::XY ll = to_ll.apply({c.x + dx, c.y + dy});
      worst = std::max(worst, std::abs(t.at(c.x + dx, c.y + dy) - f(ll.x, ll.y)));
    }
  }
  EXPECT_LT(worst, 5e-3);
}

// Declared ellipsoidal, a DEM is converted to the model's orthometric heights: H = h - N, with
// N from the same geoid grid (tolerance 1 mm: N is interpolated every 16 nodes).
TEST(Terrain, EllipsoidalDemIsConvertedWithTheGeoid) {
  test::ScratchDir dir;
  const geo::Crs utm = geo::Crs::from_epsg(32654);
  const geo::CoordinateTransform to_ll(utm, geo::Crs::wgs84());
  const double cx = 382400, cy = 3946900;
  const std::string dem = write_dem(dir, "ell.tif", "EPSG:32654", cx - 300, cy + 300, 5, 120, 120,
                                    [](double, double) { return 60.0; });
  TerrainOptions o;
  o.dem = dem;
  o.dem_vertical = VerticalReference::Ellipsoidal;
  o.model_vertical = VerticalReference::Orthometric;
  const Terrain t = Terrain::from_dem(o, utm, cx - 200, cy - 200, cx + 200, cy + 200);
  const geo::Geoid g("egm96_15.gtx");
  for (double d : {-150.0, 0.0, 170.0}) {
    const geo::XY ll = to_ll.apply({cx + d, cy - d});
    EXPECT_NEAR(t.at(cx + d, cy - d), 60.0 - g.undulation(ll.x, ll.y), 1e-3);
  }
  EXPECT_NE(t.description().find("converted to orthometric"), std::string::npos);
}

// Small nodata holes are filled (and counted); a DEM that misses the area, or leaves a gap too
// wide to fill, is refused naming the file and the uncovered extent; a missing geoid grid
// names the grid and where PROJ looked.
TEST(Terrain, DemHolesCoverageAndMissingGeoid) {
  test::ScratchDir dir;
  const geo::Crs utm = geo::Crs::from_epsg(32654);
  const double cx = 382400, cy = 3946900;
  const auto slope = [&](double x, double) { return 10.0 + 0.05 * (x - cx); };
  TerrainOptions o;
  o.dem_vertical = o.model_vertical = VerticalReference::Orthometric;
  o.step_m = 5;

  o.dem = write_dem(dir, "hole.tif", "EPSG:32654", cx - 300, cy + 300, 5, 120, 120, slope,
                    [](int i, int j) { return i >= 58 && i <= 61 && j >= 58 && j <= 61; });
  const Terrain t = Terrain::from_dem(o, utm, cx - 200, cy - 200, cx + 200, cy + 200);
  EXPECT_GT(t.filled_cells(), 0);
  // Inverse-distance filling of a 20 m hole in a plane stays within the hole's range.
  EXPECT_NEAR(t.at(cx, cy), slope(cx, cy), 0.6);

  o.dem = write_dem(dir, "far.tif", "EPSG:32654", cx + 5000, cy + 300, 5, 50, 50, slope);
  std::string e =
      error_of([&] { Terrain::from_dem(o, utm, cx - 200, cy - 200, cx + 200, cy + 200); });
  EXPECT_NE(e.find("far.tif"), std::string::npos) << e;
  EXPECT_NE(e.find("does not cover the area"), std::string::npos) << e;

  // Half the area: the eastern half lies more than 100 m beyond the DEM.
  o.dem = write_dem(dir, "half.tif", "EPSG:32654", cx - 300, cy + 300, 5, 60, 120, slope);
  e = error_of([&] { Terrain::from_dem(o, utm, cx - 200, cy - 200, cx + 200, cy + 200); });
  EXPECT_NE(e.find("half.tif"), std::string::npos) << e;
  // (the DEM ends at cx; 100 m beyond it are filled, the rest is named)
  EXPECT_NE(e.find("have no elevation within x 382500.0 .. 382605.0"), std::string::npos) << e;

  o.dem = write_dem(dir, "ok.tif", "EPSG:32654", cx - 300, cy + 300, 5, 120, 120, slope);
  o.dem_vertical = VerticalReference::Ellipsoidal;
  o.geoid = "no_such_geoid.gtx";
  e = error_of([&] { Terrain::from_dem(o, utm, cx - 200, cy - 200, cx + 200, cy + 200); });
  EXPECT_NE(e.find("ok.tif"), std::string::npos) << e;
  EXPECT_NE(e.find("no_such_geoid.gtx"), std::string::npos) << e;
  EXPECT_NE(e.find("looked in"), std::string::npos) << e;

  o.dem = dir.write("junk.tif", "not a raster");
  e = error_of([&] { Terrain::from_dem(o, utm, cx - 200, cy - 200, cx + 200, cy + 200); });
  EXPECT_NE(e.find("junk.tif"), std::string::npos) << e;
}

// A DEM declaring far more pixels over the area than its grid can use (a sparse file: 1.6e9
// pixels of 1 cm in 60 KB) is refused before the warp reads them, naming the file and the
// ways out; with an overview as coarse as the grid the warp reads the overview instead (its
// elevation, 7 m, is the answer; the full level is all zeros).
TEST(Terrain, DemOfTooManyPixelsIsRefusedUnlessItHasOverviews) {
  test::ScratchDir dir;
  GDALAllRegister();
  const geo::Crs utm = geo::Crs::from_epsg(32654);
  const double cx = 382400, cy = 3946900;
  const std::string path = dir.file("huge.tif");
  const char* opts[] = {"SPARSE_OK=TRUE", "TILED=YES", "BIGTIFF=YES", nullptr};
  GDALDataset* ds = GetGDALDriverManager()->GetDriverByName("GTiff")->Create(
      path.c_str(), 40000, 40000, 1, GDT_Float32, const_cast<char**>(opts));
  ASSERT_NE(ds, nullptr);
  double gt[6] = {cx - 200, 0.01, 0, cy + 200, 0, -0.01};
  ds->SetGeoTransform(gt);
  OGRSpatialReference srs;
  srs.importFromEPSG(32654);
  ds->SetSpatialRef(&srs);
  GDALClose(ds);
  TerrainOptions o;
  o.dem = path;
  o.dem_vertical = o.model_vertical = VerticalReference::Orthometric;
  o.step_m = 5;
  const std::string e =
      error_of([&] { Terrain::from_dem(o, utm, cx - 150, cy - 150, cx + 150, cy + 150); });
  EXPECT_NE(e.find("huge.tif"), std::string::npos) << e;
  EXPECT_NE(e.find("pixels of 0.01 m over the area"), std::string::npos) << e;
  EXPECT_NE(e.find("gdaladdo"), std::string::npos) << e;

  ds = static_cast<GDALDataset*>(GDALOpen(path.c_str(), GA_Update));
  ASSERT_NE(ds, nullptr);
  int level = 32;
  ASSERT_EQ(ds->BuildOverviews("NONE", 1, &level, 0, nullptr, nullptr, nullptr, nullptr), CE_None);
  GDALRasterBand* ovr = ds->GetRasterBand(1)->GetOverview(0);
  ASSERT_NE(ovr, nullptr);
  std::vector<float> seven(static_cast<std::size_t>(ovr->GetXSize()) * ovr->GetYSize(), 7.0f);
  ASSERT_EQ(ovr->RasterIO(GF_Write, 0, 0, ovr->GetXSize(), ovr->GetYSize(), seven.data(),
                          ovr->GetXSize(), ovr->GetYSize(), GDT_Float32, 0, 0),
            CE_None);
  GDALClose(ds);
  const Terrain t = Terrain::from_dem(o, utm, cx - 150, cy - 150, cx + 150, cy + 150);
  EXPECT_NEAR(t.at(cx, cy), 7.0, 1e-6);
}

// A VRT with raw bands reads any local file as elevations: refused as a DEM, whether it is the
// DEM itself or a VRT the DEM reads through (naming that one); a plain VRT over a GeoTIFF is a
// DEM like any other.
TEST(Terrain, VrtWithRawBandsIsRefusedAtAnyDepth) {
  test::ScratchDir dir;
  const geo::Crs utm = geo::Crs::from_epsg(32654);
  const double cx = 382400, cy = 3946900;
  const auto flat = [](double, double) { return 12.0; };
  const std::string tif =
      write_dem(dir, "ok.tif", "EPSG:32654", cx - 300, cy + 300, 5, 120, 120, flat);
  const std::string srs = "<SRS>EPSG:32654</SRS><GeoTransform>" + std::to_string(cx - 300) +
                          ", 5, 0, " + std::to_string(cy + 300) + ", 0, -5</GeoTransform>";
  const std::string raw = dir.write(
      "raw.vrt", "<VRTDataset rasterXSize=\"120\" rasterYSize=\"120\">" + srs +
                     "<VRTRasterBand dataType=\"Float32\" band=\"1\" subClass=\"VRTRawRasterBand\">"
                     "<SourceFilename relativeToVRT=\"1\">ok.tif</SourceFilename>"
                     "<ImageOffset>0</ImageOffset><PixelOffset>4</PixelOffset>"
                     "<LineOffset>480</LineOffset></VRTRasterBand></VRTDataset>\n");
  const auto over = [&](const std::string& name, const std::string& source) {
    return dir.write(name, "<VRTDataset rasterXSize=\"120\" rasterYSize=\"120\">" + srs +
                               "<VRTRasterBand dataType=\"Float32\" band=\"1\"><SimpleSource>"
                               "<SourceFilename relativeToVRT=\"1\">" +
                               source +
                               "</SourceFilename><SourceBand>1</SourceBand></SimpleSource>"
                               "</VRTRasterBand></VRTDataset>\n");
  };
  const std::string outer = over("outer.vrt", "raw.vrt");
  const std::string plain = over("plain.vrt", "ok.tif");
  TerrainOptions o;
  o.dem_vertical = o.model_vertical = VerticalReference::Orthometric;
  o.step_m = 5;
  for (const std::string& dem : {raw, outer}) {
    o.dem = dem;
    const std::string e =
        error_of([&] { Terrain::from_dem(o, utm, cx - 200, cy - 200, cx + 200, cy + 200); });
    EXPECT_NE(e.find(dem + ": a VRT with raw raster bands"), std::string::npos) << e;
    if (dem == outer) {
      EXPECT_NE(e.find("in " + raw), std::string::npos) << e;
    }
  }
  o.dem = plain;
  EXPECT_NEAR(Terrain::from_dem(o, utm, cx - 200, cy - 200, cx + 200, cy + 200).at(cx, cy), 12.0,
              1e-6);
}
