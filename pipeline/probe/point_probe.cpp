#include "point_probe.hpp"

#include <stdexcept>

#include "canyon/gnss/nav_file.hpp"
#include "canyon/gnss/sky.hpp"
#include "canyon/raytrace/engine.hpp"
#include "canyon/raytrace/scene_frame.hpp"

namespace canyon::probe {
namespace {

std::string crs_name(const geo::Crs& crs) {
  return crs.epsg() ? "EPSG:" + std::to_string(*crs.epsg()) : crs.name();
}

const std::string& building_id(const city::CityModel& model, const raytrace::Scene& scene,
                               int prism) {
  return model
      .buildings[static_cast<std::size_t>(scene.prisms()[static_cast<std::size_t>(prism)].building)]
      .id;
}

}  // namespace

ProbeResult probe_point(const ProbeRequest& q) {
  const city::CityModel model = city::load_city(q.buildings, q.load);
  gnss::NavigationSet nav;
  for (const auto& f : q.navigation) gnss::load_nav_file(nav, f, q.time);
  nav.finalize();

  // Scene z is elevation in the city model's datum: its ground is at ellipsoidal height
  // ground_height_m; heights with `agl` are above that ground.
  const double z0 = q.ground_height_m - model.ground_elevation_m;
  const geo::CoordinateTransform to_crs(geo::Crs::wgs84(), model.crs);
  const geo::XY xy = to_crs.apply({q.at.lon_deg(), q.at.lat_deg()});
  const double z = q.agl ? model.ground_elevation_m + q.at.height_m : q.at.height_m - z0;
  const raytrace::SceneFrame frame(model.crs, xy.x, xy.y, z0);
  const raytrace::Scene scene(model);
  const auto engine = q.reference_engine ? raytrace::make_reference_engine(scene)
                                         : raytrace::make_fast_engine(scene);
  const raytrace::Vec3 receiver(xy.x, xy.y, z);

  ProbeResult out;
  out.receiver = frame.to_geodetic(receiver);
  out.h_agl = z - model.ground_elevation_m;
  out.x = xy.x;
  out.y = xy.y;
  out.crs = crs_name(model.crs);
  out.time_utc = geo::format_iso8601(q.time);
  out.engine = engine->name();

  gnss::SkyQuery sq;
  sq.time = q.time;
  sq.observer = out.receiver;
  sq.mask_deg = 0.0;  // list everything above the horizon; the receiver's mask decides "used"
  const gnss::Sky sky = gnss::compute_sky(nav, sq);
  const geo::EnuFrame enu(out.receiver);
  predict::EpochSatellites sats;
  std::vector<raytrace::SignalClass> cls;
  std::vector<float> extra;
  for (const auto& s : sky.satellites) {
    const geo::Ecef& p = *s.apparent_position;
    const raytrace::TraceResult r = engine->trace(receiver, frame.from_ecef(p));
    if (r.receiver_inside) throw InsideBuilding("the receiver is inside a building at that height");
    ProbeSatellite ps;
    ps.sat = s.sat.to_string();
    ps.az_deg = s.look->azimuth_rad * geo::kRadToDeg;
    ps.el_deg = s.look->elevation_rad * geo::kRadToDeg;
    ps.cls = r.cls;
    if (r.blocked_by >= 0) ps.blocked_by = building_id(model, scene, r.blocked_by);
    if (r.reflection) {
      const auto& wall = scene.walls()[static_cast<std::size_t>(r.reflection->wall)];
      ps.reflection =
          ProbeReflection{building_id(model, scene, wall.prism), wall.edge,
                          frame.to_geodetic(r.reflection->point), r.reflection->extra_path_m};
    }
    out.satellites.push_back(std::move(ps));
    const Eigen::Vector3d to_sat = p - enu.origin_ecef();
    sats.los_enu.push_back(enu.rotate_to_enu(to_sat.normalized()));
    sats.systems.push_back(static_cast<char>(s.sat.system));
    sats.elevation_rad.push_back(s.look->elevation_rad);
    sats.range_m.push_back(to_sat.norm());
    cls.push_back(r.cls);
    // As the grid tracer stores it (float): the map and the probe see the same extra path.
    extra.push_back(r.reflection ? static_cast<float>(r.reflection->extra_path_m) : NAN);
  }

  const receiver::MultipathEnvelope envelope(q.receiver.correlator_config());
  const predict::EpochModel model_here(q.receiver, envelope, sats);
  predict::EpochModel::Scratch scratch;
  std::vector<predict::SatelliteOutcome> outcomes(sats.los_enu.size());
  out.prediction = model_here.predict(cls.data(), extra.data(), 1, scratch, outcomes.data());
  for (std::size_t k = 0; k < outcomes.size(); ++k) out.satellites[k].outcome = outcomes[k];
  const predict::CellPrediction& p = out.prediction;
  out.error_3d_m = p.error_enu.norm();
  if (p.fix) {
    out.fix_position = geo::to_geodetic(enu.to_ecef(p.error_enu));
    const city::ContactPointIndex cp(model, z);
    out.contact_points = cp.count(xy.x, xy.y, p.error_h_m, q.contact_method);
  }
  return out;
}

}  // namespace canyon::probe
