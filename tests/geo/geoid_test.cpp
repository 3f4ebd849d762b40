// The geoid undulation through canyon's Geoid against PROJ's own command-line tool on the same
// grid (Debian's proj-data egm96_15.gtx): `cct +proj=vgridshift +grids=G +multiplier=1` adds N
// to the height it is given. Both interpolate the same grid bilinearly, so they agree to the
// 4 decimals cct prints (tolerance 1e-3 m, well above its 5e-5 m rounding).
#include "canyon/geo/geoid.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

using canyon::geo::Geoid;

namespace {

// N from cct at (lon, lat), or NaN when cct is not there.
double cct_undulation(double lon, double lat) {
  char cmd[256];
  std::snprintf(cmd, sizeof cmd,
                "echo '%.6f %.6f 0 0' | cct -d 6 +proj=vgridshift +grids=egm96_15.gtx "
                "+multiplier=1 2>/dev/null",
                lon, lat);
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd, "r"), pclose);
  if (!p) return std::nan("");
  double x = 0, y = 0, z = 0;
  if (std::fscanf(p.get(), "%lf %lf %lf", &x, &y, &z) != 3) return std::nan("");
  return z;
}

}  // namespace

TEST(Geoid, UndulationMatchesCctOnTheSameGrid) {
  const Geoid g("egm96_15.gtx");
  // Shibuya, Manhattan, Hong Kong, San Francisco, and a point between grid nodes at high
  // latitude (the 15' grid: 0.125 deg off the nodes).
  const std::array<std::array<double, 2>, 5> points{{{139.7016, 35.6580},
                                                     {-73.9540, 40.7775},
                                                     {114.2250, 22.3130},
                                                     {-122.4194, 37.7749},
                                                     {10.125, 63.125}}};
  for (const auto& p : points) {
    const double ref = cct_undulation(p[0], p[1]);
    ASSERT_FALSE(std::isnan(ref)) << "cct (proj-bin) is needed for this test";
    EXPECT_NEAR(g.undulation(p[0], p[1]), ref, 1e-3) << p[0] << " " << p[1];
  }
  // Tokyo's undulation is about +36.6 m (not a sign slip: h = H + N).
  EXPECT_GT(g.undulation(139.7016, 35.6580), 30.0);
}

TEST(Geoid, MissingGridNamesTheGridAndWherePROJLooked) {
  try {
    Geoid g("no_such_geoid_grid.gtx");
    FAIL() << "a missing grid was accepted";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no_such_geoid_grid.gtx"), std::string::npos) << what;
    EXPECT_NE(what.find("looked in"), std::string::npos) << what;
    EXPECT_NE(what.find(canyon::geo::proj_search_paths()), std::string::npos) << what;
  }
}
