#pragma once
// Mapping between the Earth (ECEF, geodetic) and the scene frame: the city model's projected CRS
// for x/y and elevation above a reference ellipsoidal height for z.
//
// Satellites are placed at their real distance: S_scene = O + R_grid * ENU_O(S), where O is the
// scene origin, ENU_O the local East-North-Up frame there and R_grid the rotation from true
// north to grid north (meridian convergence). This is a tangent-plane model of the area: over a
// distance D from the origin the local vertical tilts by D / 6371 km (0.009 deg at 1 km), and the
// projection's scale factor (0.9996-1.0004 in UTM) stretches horizontal lengths; both are far
// below the accuracy of LoD1 building data.

#include <memory>

#include "canyon/geo/crs.hpp"
#include "canyon/geo/ellipsoid.hpp"
#include "canyon/geo/local_frame.hpp"
#include "canyon/raytrace/scene.hpp"

namespace canyon::raytrace {

class SceneFrame {
 public:
  // `origin_x/y` in `crs`; `z0_ellipsoidal_m` is the ellipsoidal height of scene z = 0.
  SceneFrame(const geo::Crs& crs, double origin_x, double origin_y, double z0_ellipsoidal_m);
  ~SceneFrame();

  // Pure arithmetic: thread-safe.
  Vec3 from_ecef(const geo::Ecef& position) const;
  double convergence_rad() const { return convergence_; }
  const geo::Geodetic& origin_geodetic() const { return origin_geo_; }

  // Through OGR transformations: not thread-safe (one SceneFrame per thread for these).
  Vec3 from_geodetic(const geo::Geodetic& g) const;
  geo::Geodetic to_geodetic(const Vec3& p) const;

 private:
  geo::CoordinateTransform to_crs_;
  geo::CoordinateTransform to_wgs_;
  Vec2 origin_{0, 0};
  double z0_ = 0;
  geo::Geodetic origin_geo_;
  std::unique_ptr<geo::EnuFrame> enu_;
  double convergence_ = 0;  // grid azimuth of true north [rad]
};

}  // namespace canyon::raytrace
