#pragma once
// Local East-North-Up (ENU) frame tangent to the WGS 84 ellipsoid, and azimuth/elevation.

#include <Eigen/Core>

#include "canyon/geo/ellipsoid.hpp"

namespace canyon::geo {

class EnuFrame {
 public:
  explicit EnuFrame(const Geodetic& origin);

  const Geodetic& origin() const { return origin_; }
  const Ecef& origin_ecef() const { return origin_ecef_; }

  // Position in ECEF -> ENU coordinates relative to the origin [m].
  Eigen::Vector3d to_enu(const Ecef& position) const;
  Ecef to_ecef(const Eigen::Vector3d& enu) const;
  // Direction/difference vectors (no translation).
  Eigen::Vector3d rotate_to_enu(const Eigen::Vector3d& ecef_vector) const {
    return rot_ * ecef_vector;
  }

 private:
  Geodetic origin_;
  Ecef origin_ecef_;
  Eigen::Matrix3d rot_;  // rows: east, north, up unit vectors in ECEF
};

struct AzEl {
  double azimuth_rad = 0;    // clockwise from north, [0, 2*pi)
  double elevation_rad = 0;  // above the local horizontal plane, [-pi/2, pi/2]
};

AzEl azimuth_elevation(const Eigen::Vector3d& enu_vector);

// Azimuth/elevation of `target` seen from `observer` (both ECEF).
AzEl look_angles(const EnuFrame& observer, const Ecef& target);

}  // namespace canyon::geo
