#pragma once
// WGS 84 geodetic <-> Earth-centred, Earth-fixed (ECEF) coordinates.

#include <Eigen/Core>

namespace canyon::geo {

namespace wgs84 {
inline constexpr double kSemiMajorAxis = 6378137.0;                           // a [m]
inline constexpr double kFlattening = 1.0 / 298.257223563;                    // f
inline constexpr double kEccentricitySq = kFlattening * (2.0 - kFlattening);  // e^2
inline constexpr double kSemiMinorAxis = kSemiMajorAxis * (1.0 - kFlattening);
}  // namespace wgs84

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;

using Ecef = Eigen::Vector3d;  // metres, WGS 84 / ITRF-aligned ECEF

// Geodetic position on the WGS 84 ellipsoid; angles in radians, height above the ellipsoid.
struct Geodetic {
  double lat_rad = 0;
  double lon_rad = 0;
  double height_m = 0;

  static Geodetic from_degrees(double lat_deg, double lon_deg, double height_m) {
    return {lat_deg * kDegToRad, lon_deg * kDegToRad, height_m};
  }
  double lat_deg() const { return lat_rad * kRadToDeg; }
  double lon_deg() const { return lon_rad * kRadToDeg; }
};

Ecef to_ecef(const Geodetic& position);

// Iterative inverse (converges to < 1e-12 rad in a few steps anywhere, including the poles and
// heights from the Earth's centre region to beyond GEO orbit).
Geodetic to_geodetic(const Ecef& position);

}  // namespace canyon::geo
