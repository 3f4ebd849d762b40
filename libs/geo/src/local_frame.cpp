#include "canyon/geo/local_frame.hpp"

#include <cmath>

namespace canyon::geo {

EnuFrame::EnuFrame(const Geodetic& origin) : origin_(origin), origin_ecef_(geo::to_ecef(origin)) {
  const double sl = std::sin(origin.lat_rad), cl = std::cos(origin.lat_rad);
  const double so = std::sin(origin.lon_rad), co = std::cos(origin.lon_rad);
  rot_ << -so, co, 0.0,        //
      -sl * co, -sl * so, cl,  //
      cl * co, cl * so, sl;
}

Eigen::Vector3d EnuFrame::to_enu(const Ecef& position) const {
  return rot_ * (position - origin_ecef_);
}

Ecef EnuFrame::to_ecef(const Eigen::Vector3d& enu) const {
  return origin_ecef_ + rot_.transpose() * enu;
}

AzEl azimuth_elevation(const Eigen::Vector3d& v) {
  AzEl out;
  const double horizontal = std::hypot(v.x(), v.y());
  out.elevation_rad = std::atan2(v.z(), horizontal);
  double az = std::atan2(v.x(), v.y());
  if (az < 0) az += 2 * kPi;
  out.azimuth_rad = az;
  return out;
}

AzEl look_angles(const EnuFrame& observer, const Ecef& target) {
  return azimuth_elevation(observer.to_enu(target));
}

}  // namespace canyon::geo
