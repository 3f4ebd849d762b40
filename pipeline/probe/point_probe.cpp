#include "point_probe.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "canyon/city/snap.hpp"
#include "canyon/core/seeded_normal.hpp"
#include "canyon/geo/geoid.hpp"
#include "canyon/gnss/nav_file.hpp"
#include "canyon/gnss/sky.hpp"
#include "canyon/raytrace/double_reflection.hpp"
#include "canyon/raytrace/engine.hpp"
#include "canyon/raytrace/scene_frame.hpp"
#include "canyon/raytrace/sky_view.hpp"

namespace canyon::probe {
namespace {

std::string crs_name(const geo::Crs& crs) {
  return crs.epsg() ? "EPSG:" + std::to_string(*crs.epsg()) : crs.name();
}

// The building of a prism, or "terrain".
std::string building_id(const city::CityModel& model, const raytrace::Scene& scene, int prism) {
  if (prism < 0 || prism >= scene.building_prisms()) return "terrain";
  return model
      .buildings[static_cast<std::size_t>(scene.prisms()[static_cast<std::size_t>(prism)].building)]
      .id;
}

}  // namespace

ProbeWorld load_probe_world(const ProbeRequest& q) {
  ProbeWorld w;
  w.model = city::load_city(q.buildings, q.load);
  w.nav = gnss::load_navigation(q.navigation, q.time, q.extrapolate_h);
  w.receiver = std::make_shared<const receiver::ReceiverModel>(q.receiver);
  return w;
}

struct ProbeSite::Parts {
  std::unique_ptr<raytrace::SceneFrame> frame;
  std::unique_ptr<raytrace::Scene> scene;
  std::unique_ptr<raytrace::Engine> engine;
  std::unique_ptr<city::ContactPointIndex> cp;
};

ProbeSite::ProbeSite() = default;
ProbeSite::~ProbeSite() = default;
ProbeSite::ProbeSite(ProbeSite&&) noexcept = default;

ProbeSite prepare_site(const ProbeWorld& w, const ProbeRequest& q) {
  const city::CityModel& model = w.model;
  // Scene z is elevation in the city model's vertical reference. Its ellipsoidal height: with
  // elevations in the sources (a DEM or base elevations, orthometric), z + N from the geoid;
  // with heights relative to the ground, the ground datum at --ground-height (default 0).
  const geo::CoordinateTransform to_crs(geo::Crs::wgs84(), model.crs);
  geo::XY xy = to_crs.apply({q.at.lon_deg(), q.at.lat_deg()});
  // A given constant ground (--ground-m) is an elevation as a DEM is.
  const bool absolute =
      model.terrain->source() != city::GroundSource::Flat || q.load.terrain.ground_m.has_value();
  double z0 = q.ground_height_m.value_or(0.0) - model.ground_elevation_m;
  if (absolute && !q.ground_height_m) {
    z0 = q.load.terrain.model_vertical == city::VerticalReference::Orthometric
             ? geo::Geoid(q.load.terrain.geoid).undulation(q.at.lon_deg(), q.at.lat_deg())
             : 0.0;
  }
  const double ground = model.terrain->at(xy.x, xy.y);
  double z = q.agl ? ground + q.at.height_m : q.at.height_m - z0;
  ProbeSite site;
  ProbeResult& out = site.base;
  // Surveyed points and footprints both carry metre-level errors: a point just inside a wall is
  // moved out; a deeper one is refused naming the building.
  const city::SnapResult snap = city::snap_outside(model, xy.x, xy.y, z, q.snap_m);
  if (snap.was_inside && !snap.moved) {
    char what[200];
    std::snprintf(what, sizeof what, "inside a building (%s) at that height, %.2f m from its wall",
                  snap.building.c_str(), snap.depth_m);
    throw InsideBuilding(
        std::string(what) +
        (snap.depth_m <= q.snap_m
             ? " (no free point within --snap-m)"
             : " (beyond --snap-m " + std::to_string(q.snap_m).substr(0, 4) + " m)"));
  }
  if (snap.moved) {
    xy = {snap.x, snap.y};
    out.snapped_m = snap.shift_m;
    out.snapped_from = snap.building;
    // A height above the ground stays above the ground where the point now is.
    if (q.agl) z = model.terrain->at(xy.x, xy.y) + q.at.height_m;
  }
  site.parts_ = std::make_unique<ProbeSite::Parts>();
  ProbeSite::Parts& parts = *site.parts_;
  parts.frame = std::make_unique<raytrace::SceneFrame>(model.crs, xy.x, xy.y, z0);
  // Terrain occludes every satellite listed (down to the horizon: the probe lists them all).
  raytrace::SceneOptions scene_options;
  scene_options.terrain.receivers = std::array<double, 4>{xy.x, xy.y, xy.x, xy.y};
  scene_options.terrain.receiver_agl_m = std::max(0.0, z - model.terrain->at(xy.x, xy.y));
  parts.scene = std::make_unique<raytrace::Scene>(model, scene_options);
  parts.engine = q.reference_engine ? raytrace::make_reference_engine(*parts.scene)
                                    : raytrace::make_fast_engine(*parts.scene);
  parts.cp = std::make_unique<city::ContactPointIndex>(model, z);
  site.receiver_xyz = raytrace::Vec3(xy.x, xy.y, z);
  out.receiver = parts.frame->to_geodetic(site.receiver_xyz);
  out.ground_m = model.terrain->at(xy.x, xy.y);
  out.h_agl = z - out.ground_m;
  out.x = xy.x;
  out.y = xy.y;
  out.crs = crs_name(model.crs);
  out.engine = parts.engine->name();
  out.sky_view_factor = raytrace::sky_view_factor(*parts.scene, site.receiver_xyz);
  site.receiver = w.receiver;
  return site;
}

ProbeResult probe_epoch(const ProbeWorld& w, const ProbeSite& site, const ProbeRequest& q,
                        const geo::GpsTime& time) {
  const city::CityModel& model = w.model;
  const ProbeSite::Parts& parts = *site.parts_;
  const raytrace::Scene& scene = *parts.scene;
  ProbeResult out = site.base;
  out.time_utc = geo::format_iso8601(time);
  const raytrace::Vec3& receiver = site.receiver_xyz;

  gnss::SkyQuery sq;
  sq.time = time;
  sq.observer = out.receiver;
  sq.mask_deg = 0.0;  // list everything above the horizon; the receiver's mask decides "used"
  const gnss::Sky sky = gnss::compute_sky(w.nav, sq);
  const geo::EnuFrame enu(out.receiver);
  predict::EpochSatellites sats;
  std::vector<raytrace::SignalClass> cls;
  std::vector<float> extra;
  std::vector<std::int32_t> walls;
  std::vector<std::int32_t> far_walls;
  std::vector<raytrace::DiffractionPath> diffraction;
  const bool diffract = site.receiver->settings().diffraction;
  const bool double_reflect = site.receiver->settings().double_reflection;
  for (const auto& s : sky.satellites) {
    const geo::Ecef& p = *s.apparent_position;
    const raytrace::Vec3 sat_xyz = parts.frame->from_ecef(p);
    raytrace::TraceResult r = parts.engine->trace(receiver, sat_xyz);
    if (r.receiver_inside) throw InsideBuilding("the receiver is inside a building at that height");
    // A blocked signal that no single reflection reaches may come off two walls in turn.
    raytrace::DoubleReflection twice;
    if (double_reflect && r.cls == raytrace::SignalClass::BLOCKED) {
      twice = raytrace::shortest_double_reflection(scene, receiver, sat_xyz);
      if (twice.valid()) {
        r.cls = raytrace::SignalClass::NLOS;
        r.reflection = raytrace::Reflection{twice.near_wall, twice.near_point, twice.extra_path_m};
      }
    }
    ProbeSatellite ps;
    ps.sat = s.sat.to_string();
    ps.az_deg = s.look->azimuth_rad * geo::kRadToDeg;
    ps.el_deg = s.look->elevation_rad * geo::kRadToDeg;
    ps.cls = r.cls;
    if (r.blocked_by != -1) ps.blocked_by = building_id(model, scene, r.blocked_by);
    if (r.reflection) {
      const auto& wall = scene.walls()[static_cast<std::size_t>(r.reflection->wall)];
      ps.reflection = ProbeReflection{building_id(model, scene, wall.prism), wall.edge,
                                      parts.frame->to_geodetic(r.reflection->point),
                                      r.reflection->extra_path_m, std::nullopt};
      if (twice.valid()) {
        const auto& far = scene.walls()[static_cast<std::size_t>(twice.far_wall)];
        ps.reflection->far = ProbeBounce{building_id(model, scene, far.prism), far.edge,
                                         parts.frame->to_geodetic(twice.far_point)};
      }
    }
    out.satellites.push_back(std::move(ps));
    const Eigen::Vector3d to_sat = p - enu.origin_ecef();
    sats.los_enu.push_back(enu.rotate_to_enu(to_sat.normalized()));
    sats.systems.push_back(static_cast<char>(s.sat.system));
    sats.prns.push_back(s.sat.prn);
    sats.elevation_rad.push_back(s.look->elevation_rad);
    sats.range_m.push_back(to_sat.norm());
    cls.push_back(r.cls);
    // As the grid tracer stores it (float): the map and the probe see the same extra path.
    extra.push_back(r.reflection ? static_cast<float>(r.reflection->extra_path_m) : NAN);
    walls.push_back(r.reflection ? r.reflection->wall : -1);
    far_walls.push_back(twice.valid() ? twice.far_wall : -1);
    diffraction.push_back(diffract && (r.cls == raytrace::SignalClass::BLOCKED ||
                                       r.cls == raytrace::SignalClass::NLOS)
                              ? raytrace::roof_diffraction(scene, receiver, sat_xyz)
                              : raytrace::DiffractionPath{});
    if (diffraction.back().valid()) out.satellites.back().diffraction = diffraction.back();
  }

  const predict::EpochModel model_here(*site.receiver, sats);
  predict::EpochModel::Scratch scratch;
  std::vector<predict::SatelliteOutcome> outcomes(sats.los_enu.size());
  std::vector<double> noise;
  if (q.code_noise_seed) {
    std::uint64_t key = combine_key(*q.code_noise_seed, static_cast<std::uint64_t>(time.ns()));
    key = combine_key(key, static_cast<std::uint64_t>(std::llround(out.x * 1000.0)));
    key = combine_key(key, static_cast<std::uint64_t>(std::llround(out.y * 1000.0)));
    for (const auto& s : out.satellites) noise.push_back(standard_normal(combine_key(key, s.sat)));
  }
  const predict::CellRays rays{cls.data(),
                               extra.data(),
                               walls.data(),
                               1,
                               &scene.walls(),
                               diffraction.data(),
                               noise.empty() ? nullptr : noise.data(),
                               double_reflect ? far_walls.data() : nullptr};
  out.prediction = model_here.predict(rays, scratch, outcomes.data());
  for (std::size_t k = 0; k < outcomes.size(); ++k) out.satellites[k].outcome = outcomes[k];
  const predict::CellPrediction& p = out.prediction;
  out.error_3d_m = p.error_enu.norm();
  if (p.fix) {
    out.fix_position = geo::to_geodetic(enu.to_ecef(p.error_enu));
    out.contact_points = parts.cp->count(out.x, out.y, p.error_h_m, q.contact_method);
  }
  return out;
}

ProbeResult probe_point(const ProbeRequest& q) {
  const ProbeWorld world = load_probe_world(q);
  const ProbeSite site = prepare_site(world, q);
  return probe_epoch(world, site, q, q.time);
}

}  // namespace canyon::probe
