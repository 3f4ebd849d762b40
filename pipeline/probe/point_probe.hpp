#pragma once
// The probe stage (`canyon probe`): one receiver point at one instant, every satellite above the
// horizon traced against the city (direct path, blocking building, shortest wall reflection),
// and the receiver's fix there by the same per-cell model the map stage applies to every cell
// (libs/predict), seen from the point itself.

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "canyon/city/city_model.hpp"
#include "canyon/city/contact_points.hpp"
#include "canyon/geo/ellipsoid.hpp"
#include "canyon/geo/time.hpp"
#include "canyon/gnss/navigation_set.hpp"
#include "canyon/predict/epoch_model.hpp"
#include "canyon/raytrace/scene.hpp"
#include "canyon/receiver/receiver_model.hpp"
#include "canyon/receiver/receiver_settings.hpp"

namespace canyon::probe {

struct ProbeRequest {
  std::vector<std::string> buildings;
  city::LoadOptions load;
  std::vector<std::string> navigation;
  double extrapolate_h = 0;  // broadcast records propagated this far past their validity
  geo::GpsTime time;
  // Latitude, longitude and height: above the ellipsoid, or with `agl` above the model's ground.
  geo::Geodetic at;
  bool agl = false;  // at.height_m is above the local ground (the terrain at the point)
  // Ellipsoidal height of the model's ground datum when its heights are relative (sources
  // without elevations); with elevations, the geoid grid of `load.terrain` converts them.
  std::optional<double> ground_height_m;
  double snap_m = 3;  // a point at most this far inside a footprint is moved out
  bool reference_engine = false;
  receiver::ReceiverSettings receiver;
  city::ContactMethod contact_method = city::ContactMethod::ExactWalls;
  // Code tracking noise (predict::CellRays::code_noise), or none: each satellite's draw is
  // keyed by this seed, the epoch, the satellite and the receiver's position (to the mm), so a
  // run reproduces whatever the thread order.
  std::optional<std::uint64_t> code_noise_seed;
};

struct ProbeBounce {
  std::string building;
  int edge = 0;
  geo::Geodetic point;
};

// The reflection the signal arrives by: off one wall, or (receiver.double_reflection) off two in
// turn, the wall seen from the receiver first here and `far` the one the signal met first.
struct ProbeReflection {
  std::string building;
  int edge = 0;
  geo::Geodetic point;
  double extra_path_m = 0;
  std::optional<ProbeBounce> far;
};

struct ProbeSatellite {
  std::string sat;
  double az_deg = 0, el_deg = 0;
  raytrace::SignalClass cls = raytrace::SignalClass::BLOCKED;
  std::optional<std::string> blocked_by;  // a building blocking the direct path
  std::optional<ProbeReflection> reflection;
  // The path over the roof edges (receiver.diffraction; BLOCKED and NLOS rays).
  std::optional<raytrace::DiffractionPath> diffraction;
  predict::SatelliteOutcome outcome;
};

struct ProbeResult {
  geo::Geodetic receiver;    // where it was evaluated (ellipsoidal height)
  double ground_m = 0;       // the ground elevation under it (the model's vertical reference)
  double h_agl = 0;          // above that ground
  double x = 0, y = 0;       // in the model's CRS
  double snapped_m = 0;      // how far it was moved out of a footprint (0: not)
  std::string snapped_from;  // the building it was moved out of
  std::string crs, time_utc, engine;
  // The point's sky-view factor (raytrace/sky_view.hpp): the share of the sky, cosine-weighted,
  // that the buildings and the terrain leave open. Geometry only: the same at every instant.
  double sky_view_factor = 0;
  std::vector<ProbeSatellite> satellites;
  predict::CellPrediction prediction;
  std::optional<geo::Geodetic> fix_position;  // truth + the fix error, when there is a fix
  double error_3d_m = 0;
  // Buildings standing at the receiver's height whose walls lie within the fix's horizontal
  // error (with the floor): what the map's `cp` holds for one epoch.
  std::optional<int> contact_points;
};

// The point is inside a building at its height, deeper than the snapping tolerance.
struct InsideBuilding : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws InputError for unreadable inputs and InsideBuilding.
ProbeResult probe_point(const ProbeRequest& request);

// The same in three steps, for many points and instants (canyon validate): the city model and
// the navigation data loaded once; a point's scene prepared once (snapped out of a footprint,
// its ground, its terrain occluders); then any instant.
struct ProbeWorld {
  city::CityModel model;
  gnss::NavigationSet nav;
  // Built once from the request's receiver settings (its envelopes take up to seconds with
  // the Fresnel model): every site prepared in this world shares it.
  std::shared_ptr<const receiver::ReceiverModel> receiver;
};
// Buildings, load, navigation, time, receiver.
ProbeWorld load_probe_world(const ProbeRequest& request);

class ProbeSite {
 public:
  ProbeSite();
  ~ProbeSite();
  ProbeSite(ProbeSite&&) noexcept;
  ProbeResult base;  // the point's fields (receiver, ground, snapping, CRS, engine)
  raytrace::Vec3 receiver_xyz{0, 0, 0};
  std::shared_ptr<const receiver::ReceiverModel> receiver;  // the world's

 private:
  struct Parts;
  std::unique_ptr<Parts> parts_;
  friend ProbeSite prepare_site(const ProbeWorld&, const ProbeRequest&);
  friend ProbeResult probe_epoch(const ProbeWorld&, const ProbeSite&, const ProbeRequest&,
                                 const geo::GpsTime&);
};
// Throws InsideBuilding for a point inside a building beyond request.snap_m.
ProbeSite prepare_site(const ProbeWorld& world, const ProbeRequest& request);  // request.at
ProbeResult probe_epoch(const ProbeWorld& world, const ProbeSite& site, const ProbeRequest& request,
                        const geo::GpsTime& time);

}  // namespace canyon::probe
