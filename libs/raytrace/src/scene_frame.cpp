#include "canyon/raytrace/scene_frame.hpp"

#include <cmath>

namespace canyon::raytrace {

SceneFrame::SceneFrame(const geo::Crs& crs, double origin_x, double origin_y, double z0)
    : to_crs_(geo::Crs::wgs84(), crs),
      to_wgs_(crs, geo::Crs::wgs84()),
      origin_(origin_x, origin_y),
      z0_(z0) {
  const geo::XY ll = to_wgs_.apply({origin_x, origin_y});
  origin_geo_ = geo::Geodetic::from_degrees(ll.y, ll.x, z0);
  enu_ = std::make_unique<geo::EnuFrame>(origin_geo_);
  // Grid azimuth of the meridian through the origin, from a point 0.01 deg further north.
  const geo::XY north = to_crs_.apply({ll.x, ll.y + 0.01});
  convergence_ = std::atan2(north.x - origin_x, north.y - origin_y);
}

SceneFrame::~SceneFrame() = default;

Vec3 SceneFrame::from_ecef(const geo::Ecef& position) const {
  const Eigen::Vector3d enu = enu_->to_enu(position);
  const double c = std::cos(convergence_), s = std::sin(convergence_);
  return {origin_.x() + enu.x() * c + enu.y() * s, origin_.y() - enu.x() * s + enu.y() * c,
          enu.z()};
}

Vec3 SceneFrame::from_geodetic(const geo::Geodetic& g) const {
  const geo::XY p = to_crs_.apply({g.lon_deg(), g.lat_deg()});
  return {p.x, p.y, g.height_m - z0_};
}

geo::Geodetic SceneFrame::to_geodetic(const Vec3& p) const {
  const geo::XY ll = to_wgs_.apply({p.x(), p.y()});
  return geo::Geodetic::from_degrees(ll.y, ll.x, p.z() + z0_);
}

}  // namespace canyon::raytrace
