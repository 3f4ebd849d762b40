#pragma once
// Geometry of a signal received at a known place and time: light-time iteration (the satellite
// is evaluated at transmission time) and the Earth-rotation (Sagnac) correction (the satellite
// position is rotated about z by w_e * tau into the ECEF frame of the reception instant).
// Omitting the rotation biases fixes by tens of metres.

#include <functional>

#include "canyon/geo/ellipsoid.hpp"
#include "canyon/gnss/orbit.hpp"

namespace canyon::gnss {

struct SignalPath {
  geo::GpsTime transmit_time;
  SatelliteState at_transmit;            // in the ECEF frame of the transmission instant
  geo::Ecef satellite_in_receive_frame;  // rotated into the reception-instant frame
  double range_m = 0;                    // |satellite_in_receive_frame - receiver|
  double light_time_s = 0;
};

using OrbitFunction = std::function<SatelliteState(geo::GpsTime)>;

// Converges to < 1 ps in 3-4 iterations. `omega_e` is the Earth rotation rate [rad/s].
SignalPath signal_path(const OrbitFunction& orbit, const geo::Ecef& receiver,
                       geo::GpsTime receive_time, double omega_e = 7.2921151467e-5);

// Rotation of an ECEF position about z by the angle the Earth turns in `seconds`.
geo::Ecef earth_rotation(const geo::Ecef& position, double seconds,
                         double omega_e = 7.2921151467e-5);

}  // namespace canyon::gnss
