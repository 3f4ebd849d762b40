#include "map_inputs.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "canyon/core/digest.hpp"
#include "canyon/core/error.hpp"
#include "canyon/geo/geoid.hpp"
#include "canyon/geo/local_frame.hpp"
#include "canyon/gnss/nav_file.hpp"
#include "canyon/gnss/sky.hpp"

namespace canyon::map {
namespace {
// Version of the unit computation: bump when the physics or the raster content changes, so
// stores made by an older canyon are recomputed rather than trusted.
constexpr const char* kUnitModelVersion = "canyon-map-unit/4";
}  // namespace

MapInputs::MapInputs(const job::Job& job, const MapLayout& layout) : job_(job), layout_(layout) {
  model_ = city::load_city(job.building_files, job::city_load_options(job, layout.area()));

  // Scene z = 0 is the ellipsoid: the model's ground datum sits at ellipsoidal height 0. Over a
  // 20,000 km satellite range a few tens of metres of datum offset move look angles by < 1e-5 deg.
  const auto& a = layout.area();
  frame_ = std::make_unique<raytrace::SceneFrame>(
      model_.crs, 0.5 * (a.min_x + a.max_x), 0.5 * (a.min_y + a.max_y), -model_.ground_elevation_m);

  receiver_ = std::make_unique<receiver::ReceiverModel>(job.receiver);
  if (job.integrity.enabled) error_model_ = receiver::ErrorModel::read(job.error_model);

  const gnss::NavigationSet nav =
      gnss::load_navigation(job.navigation_files, job.time.start, job.extrapolate_hours);
  const geo::EnuFrame enu(frame_->origin_geodetic());
  for (const Slot& slot : layout.slots()) {
    std::vector<EpochSky> epochs;
    Sha256 digest;
    for (const geo::GpsTime& t : slot.epochs) {
      gnss::SkyQuery q;
      q.time = t;
      q.observer = frame_->origin_geodetic();
      q.mask_deg = job.receiver.mask_deg;
      q.explain_unavailable = false;
      EpochSky e;
      e.time = t;
      predict::EpochSatellites sats;
      digest.update_int(t.ns());
      for (const auto& s : gnss::compute_sky(nav, q).satellites) {
        const geo::Ecef& p = *s.apparent_position;
        e.ids.push_back(s.sat.to_string());
        e.sources.push_back(s.source);
        e.age_s.push_back(s.age_s);
        e.scene.push_back(frame_->from_ecef(p));
        const Eigen::Vector3d to_sat = p - enu.origin_ecef();
        sats.los_enu.push_back(enu.rotate_to_enu(to_sat.normalized()));
        sats.systems.push_back(static_cast<char>(s.sat.system));
        sats.prns.push_back(s.sat.prn);
        sats.elevation_rad.push_back(s.look->elevation_rad);
        sats.range_m.push_back(to_sat.norm());
        const Eigen::Vector3d& u = sats.los_enu.back();
        e.integrity.az_rad.push_back(std::atan2(u.x(), u.y()));
        e.integrity.el_rad.push_back(s.look->elevation_rad);
        e.integrity.systems.push_back(static_cast<char>(s.sat.system));
        digest.update_field(e.ids.back());
        for (int k = 0; k < 3; ++k) digest.update_int(std::llround(e.scene.back()[k] * 1000.0));
      }
      e.model = std::make_unique<predict::EpochModel>(*receiver_, sats);
      epochs.push_back(std::move(e));
    }
    slots_.push_back(std::move(epochs));
    slot_digests_.push_back(digest.hex());
  }

  // Halo: a building can block or reflect a signal from elevation >= mask at a receiver at
  // height z only within (top - z) / tan(mask) horizontally (a reflection point on a wall at
  // distance d is at z + d tan(el) <= top, and the legs' blockers lie within that reach too).
  // The mask is lowered by 0.1 deg because a cell's elevations differ slightly from the centre's.
  // Fixed altitudes: above the geoid are the scene's own heights when the model is orthometric;
  // above the ellipsoid they are lower by the geoid undulation at the area's centre (it
  // changes by centimetres over a city).
  const bool orthometric = job.terrain.model_vertical == city::VerticalReference::Orthometric;
  if ((job.grid.heights_reference == job::HeightsReference::Ellipsoid) == orthometric &&
      job.grid.heights_reference != job::HeightsReference::Ground) {
    const geo::Geodetic c = frame_->origin_geodetic();
    const double n = geo::Geoid(job.terrain.geoid).undulation(c.lon_deg(), c.lat_deg());
    altitude_offset_ = orthometric ? -n : n;
  }
  double max_top = model_.terrain->max();
  for (const auto& b : model_.buildings) max_top = std::max(max_top, b.top_m);
  const double mask = (job.receiver.mask_deg - 0.1) * geo::kDegToRad;
  if (job.grid.halo_m >= 0) {
    halo_m_ = job.grid.halo_m;
  } else if (mask <= 0) {
    halo_m_ = 1e7;  // every building
  } else {
    halo_m_ = std::max(0.0, max_top - lowest_z(0)) / std::tan(mask) + 2 * job.grid.resolution_m;
  }

  Sha256 p;
  p.update_field(kUnitModelVersion);
  // Every receiver setting (what the profile resolved to, not its name: equal values, equal
  // units), through the one field table.
  receiver::add_to_digest(p, job.receiver);
  // The choices by their spellings (what fingerprints held when they were strings: a re-run
  // reuses the units).
  p.update_field(city::to_string(job.contact.method))
      .update_field(spelling(store::kErrorStatistics, job.contact.error_stat))
      .update_double(halo_m_);
  p.update_field(layout.grid_definition().key());
  p.update_double(model_.ground_elevation_m)
      .update_field(spelling(job::kHeightsReferences, job.grid.heights_reference));
  p.update_double(altitude_offset_);
  if (error_model_) {
    // Integrity: the error model's bins (not its provenance) and the budget.
    const job::Integrity& in = job.integrity;
    p.update_field("integrity");
    for (double e : error_model_->el_edges_deg) p.update_double(e);
    for (double e : error_model_->cn0_edges_dbhz) p.update_double(e);
    for (const receiver::ErrorBin& b : error_model_->bins) {
      p.update_int(static_cast<int>(b.cls)).update_int(b.el_bin).update_int(b.cn0_bin);
      p.update_double(b.sigma_m).update_double(b.bias_lo_m).update_double(b.bias_hi_m);
    }
    p.update_double(in.budget.p_hmi).update_double(in.budget.p_fa).update_double(in.budget.p_sat);
    p.update_double(in.budget.p_const).update_double(in.alert_limit_m);
  }
  // The ground: it places every receiver and occludes.
  const city::Terrain& t = *model_.terrain;
  p.update_field(city::to_string(t.source())).update_double(t.min());
  // Layers over sloping ground are traced at each cell's own elevation since session 25 (they
  // were moved to 0.5 m bands before): units of such layers made earlier are recomputed; flat
  // and fixed-altitude layers, whose answers did not change, are not.
  if (job.grid.heights_reference == job::HeightsReference::Ground && t.max() > t.min())
    p.update_field("layers-at-own-elevations");
  p.update_int(t.nx()).update_int(t.ny()).update_double(t.grid_x0()).update_double(t.grid_y0());
  p.update_double(t.step());
  for (int j = 0; j < t.ny(); ++j)
    for (int i = 0; i < t.nx(); ++i) p.update_double(t.node(i, j));
  parameters_digest_ = p.hex();
}

MapInputs::~MapInputs() = default;

MapInputs::Elevations MapInputs::layer_elevations(const raytrace::GridLayer& grid,
                                                  int height) const {
  const double h = layout_.heights()[static_cast<std::size_t>(height)].agl_m;
  const bool above_ground = job_.grid.heights_reference == job::HeightsReference::Ground;
  Elevations e;
  e.z.resize(grid.size());
  e.below_ground.assign(grid.size(), 0);
  const city::Terrain& t = *model_.terrain;
  for (int j = 0; j < grid.ny; ++j) {
    for (int i = 0; i < grid.nx; ++i) {
      const std::size_t c = static_cast<std::size_t>(j) * static_cast<std::size_t>(grid.nx) +
                            static_cast<std::size_t>(i);
      const raytrace::Vec3 p = grid.cell(i, j);
      const double ground = t.at(p.x(), p.y());
      e.z[c] = above_ground ? ground + h : altitude_offset_ + h;
      e.below_ground[c] = !above_ground && ground >= e.z[c];
    }
  }
  return e;
}

raytrace::TerrainOcclusion MapInputs::terrain_occlusion(const store::TileDef& tile) const {
  raytrace::TerrainOcclusion o;
  o.receivers = std::array<double, 4>{tile.x_min, tile.y_min, tile.x_max, tile.y_max};
  // Heights above the ground: the lowest layer's; fixed altitudes may come down to the ground.
  double lowest = 1e300;
  for (const auto& h : layout_.heights()) lowest = std::min(lowest, h.agl_m);
  o.receiver_agl_m =
      job_.grid.heights_reference == job::HeightsReference::Ground ? std::max(0.0, lowest) : 0.0;
  o.mask_deg = std::max(0.0, job_.receiver.mask_deg - 0.1);  // as for the halo
  return o;
}

double MapInputs::lowest_z(int height) const {
  const double h = layout_.heights()[static_cast<std::size_t>(height)].agl_m;
  return job_.grid.heights_reference == job::HeightsReference::Ground ? model_.terrain->min() + h
                                                                      : altitude_offset_ + h;
}

}  // namespace canyon::map
