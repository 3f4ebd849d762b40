#include "report_data.hpp"

#include <ogr_geometry.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <set>

#include "canyon/city/city_model.hpp"
#include "canyon/geo/crs.hpp"
#include "canyon/gnss/nav_file.hpp"
#include "canyon/gnss/sky.hpp"
#include "canyon/receiver/envelope.hpp"
#include "canyon/store/tile_store.hpp"
#include "job_file.hpp"
#include "planner_kind.hpp"

namespace canyon::report {
namespace {
namespace fs = std::filesystem;

std::string system_colour(char letter) {
  switch (letter) {
    case 'G':
      return "#1f77b4";
    case 'R':
      return "#d62728";
    case 'E':
      return "#2ca02c";
    case 'C':
      return "#ff7f0e";
    case 'J':
      return "#9467bd";
    case 'I':
      return "#8c564b";
    default:
      return "#7f7f7f";
  }
}

PlanSection read_plan(const std::string& dir) {
  PlanSection p;
  p.rows = read_metrics_csv((fs::path(dir) / "metrics.csv").string());
  p.routes = read_routes_geojson((fs::path(dir) / "routes.geojson").string());
  p.comparison = read_csv_rows((fs::path(dir) / "comparison.csv").string());
  p.paired = read_csv_rows((fs::path(dir) / "paired.csv").string());
  p.ka_sweep = read_csv_rows((fs::path(dir) / "ka_sweep.csv").string());
  std::set<std::string> failed;
  for (const auto& r : p.rows) {
    if (std::find(p.ids.begin(), p.ids.end(), r.id) == p.ids.end()) p.ids.push_back(r.id);
    if (r.status != "ok") failed.insert(r.id);
  }
  p.failed_requests = static_cast<long>(failed.size());
  for (const planner::PlannerKind kind : planner::batch_planners()) {
    const std::string planner = to_string(kind);
    PlannerMeans m;
    m.planner = planner;
    double e = 0;
    for (const auto& r : p.rows) {
      if (r.planner != planner || !r.chosen || r.status != "ok") continue;
      ++m.requests;
      m.distance_m += r.distance_m;
      m.cp += r.mean_cp;
      if (std::isfinite(r.mean_error_m)) e += r.mean_error_m, ++m.with_error;
    }
    if (!m.requests) continue;
    m.distance_m /= m.requests;
    m.cp /= m.requests;
    if (m.with_error) m.error_m = e / m.with_error;
    p.table3.push_back(m);
  }
  return p;
}

// The published slot the report is about: --slot, else the routes' slot, else the first.
store::SlotState choose_slot(const store::TileStore& store, const ReportOptions& o,
                             const std::optional<PlanSection>& plan) {
  if (o.slot) return store.slot_at(*o.slot).state();  // the one rule of every command
  const std::string routes_slot =
      plan && !plan->routes.empty() ? plan->routes.front().slot : std::string();
  for (const store::PublishedSlot& s : store.published_slots())
    if (routes_slot.empty() || s.id() == routes_slot) return s.state();
  throw std::runtime_error(
      o.store_dir + ": no published slot" +
      (routes_slot.empty() ? "" : " (the routes were planned on slot " + routes_slot + ")"));
}

}  // namespace

std::vector<MapFootprint> footprints_in(const city::CityModel& model,
                                        const planner::SlotLayers& layers) {
  const int cols = layers.layers.empty() ? 0 : layers.layers.front().grid.width;
  const int rows = layers.layers.empty() ? 0 : layers.layers.front().grid.height;
  const double x0 = layers.left, x1 = layers.left + cols * layers.pixel;
  const double y1 = layers.top, y0 = layers.top - rows * layers.pixel;
  std::vector<MapFootprint> out;
  // The columns of one decomposed LoD2 solid (thousands of slivers for a viaduct) are drawn as
  // their union, the source feature's outline, not one outline per column.
  std::map<int, std::unique_ptr<OGRMultiPolygon>> solids;
  const auto ring_of = [](const city::Ring& ring) {
    auto r = std::make_unique<OGRLinearRing>();
    for (const auto& p : ring) r->addPoint(p.x, p.y);
    r->closeRings();
    return r;
  };
  const auto add_polygon = [](MapFootprint& f, const OGRPolygon& poly) {
    const auto add_ring = [&](const OGRLinearRing* ring) {
      if (!ring) return;
      std::vector<XY> r;
      for (int k = 0; k < ring->getNumPoints(); ++k) r.push_back({ring->getX(k), ring->getY(k)});
      f.rings.push_back(std::move(r));
    };
    add_ring(poly.getExteriorRing());
    for (int k = 0; k < poly.getNumInteriorRings(); ++k) add_ring(poly.getInteriorRing(k));
  };
  for (const auto& b : model.buildings) {
    double bx0 = 1e300, bx1 = -1e300, by0 = 1e300, by1 = -1e300;
    for (const auto& p : b.footprint.outer) {
      bx0 = std::min(bx0, p.x), bx1 = std::max(bx1, p.x);
      by0 = std::min(by0, p.y), by1 = std::max(by1, p.y);
    }
    if (bx1 < x0 || bx0 > x1 || by1 < y0 || by0 > y1) continue;
    if (b.solid >= 0) {
      auto& mp = solids[b.solid];
      if (!mp) mp = std::make_unique<OGRMultiPolygon>();
      OGRPolygon poly;
      poly.addRingDirectly(ring_of(b.footprint.outer).release());
      for (const auto& hole : b.footprint.holes) poly.addRingDirectly(ring_of(hole).release());
      mp->addGeometry(&poly);
      continue;
    }
    MapFootprint f;
    auto add = [&](const city::Ring& ring) {
      std::vector<XY> r;
      for (const auto& p : ring) r.push_back({p.x, p.y});
      f.rings.push_back(std::move(r));
    };
    add(b.footprint.outer);
    for (const auto& hole : b.footprint.holes) add(hole);
    out.push_back(std::move(f));
  }
  for (auto& [_, mp] : solids) {
    // Columns share edges: their union is the outline. Without GEOS, or if the union fails,
    // each column is drawn (what the map showed before).
    std::unique_ptr<OGRGeometry> u(mp->UnionCascaded());
    const OGRGeometry* g = u ? u.get() : mp.get();
    const auto type = wkbFlatten(g->getGeometryType());
    MapFootprint f;
    if (type == wkbPolygon) {
      add_polygon(f, *g->toPolygon());
    } else if (type == wkbMultiPolygon) {
      for (const auto* part : *g->toMultiPolygon()) add_polygon(f, *part);
    }
    if (!f.rings.empty()) out.push_back(std::move(f));
  }
  return out;
}

namespace {

ReceiverSection receiver_section(const job::Job& job, const store::SlotState& slot) {
  ReceiverSection r;
  const receiver::MultipathEnvelope env(job.receiver.correlator_config());
  r.correlator = receiver::to_string(job.receiver.correlator);
  r.spacing_chips = job.receiver.spacing_chips;
  r.attenuation_db = job.receiver.attenuation_db;
  r.in_phase = {"in phase (upper bound)", "#d73027", {}, {}, false};
  r.out_of_phase = {"out of phase", "#1f3fff", {}, {}, true};
  for (std::size_t i = 0; i < env.in_phase_chips().size(); i += 5) {
    const double delay_m = static_cast<double>(i) * env.step_chips() * receiver::kChipLengthM;
    r.in_phase.x.push_back(delay_m);
    r.in_phase.y.push_back(env.in_phase_chips()[i] * receiver::kChipLengthM);
    r.out_of_phase.x.push_back(delay_m);
    r.out_of_phase.y.push_back(env.out_of_phase_chips()[i] * receiver::kChipLengthM);
  }
  const geo::GpsTime t = geo::parse_iso8601(slot.slot.start_utc);
  const gnss::NavigationSet nav =
      gnss::load_navigation(job.navigation_files, t, job.extrapolate_hours);
  const job::WorkingArea area = job::working_area(job);
  gnss::SkyQuery q;
  q.time = t;
  q.observer = geo::Geodetic::from_degrees(area.centre_lat, area.centre_lon, 0);
  q.mask_deg = 0;
  q.explain_unavailable = false;
  r.mask_deg = job.receiver.mask_deg;
  for (const auto& s : gnss::compute_sky(nav, q).satellites) {
    if (!s.look) continue;
    const std::string sid = s.sat.to_string();
    const double el = s.look->elevation_rad * 180 / M_PI;
    if (el >= r.mask_deg) ++r.above_mask, ++r.per_system[sid[0]];
    r.sky.push_back({sid, s.look->azimuth_rad * 180 / M_PI, el, system_colour(sid[0])});
  }
  return r;
}

// The job: buildings, receiver and navigation. Optional: the store is readable without it.
void add_job_parts(ReportData& d, const ReportOptions& o, Reporter& reporter) {
  std::string job_path = o.job_path;
  if (job_path.empty() && !d.runs.empty()) job_path = d.runs.back().info.job_path;
  if (job_path.empty() || !fs::exists(job_path)) {
    d.notes.push_back("No job file (" +
                      (job_path.empty() ? std::string("none recorded") : job_path + " is gone") +
                      "): buildings, receiver envelope and sky plot are left out. Pass --job.");
    return;
  }
  reporter.info("job " + job_path + ": loading buildings and navigation");
  const job::Job job = job::read_job(job_path);
  if (job::store_grid(job).key() != d.grid.key()) {
    d.notes.push_back("The job " + job_path +
                      " no longer describes this store's grid: buildings, receiver envelope and "
                      "sky plot are left out.");
    return;
  }
  d.footprints = footprints_in(
      city::load_city(job.building_files, job::city_load_options(job, job::working_area(job))),
      d.layers);
  d.receiver = receiver_section(job, d.slot);
}

}  // namespace

void read_validation_dir(const std::string& dir, std::optional<ValidationSection>& sites,
                         std::optional<ObsValidationSection>& obs) {
  if (dir.empty()) return;
  if (is_obs_validation_dir(dir))
    obs = read_obs_validation(dir);
  else
    sites = read_validation(dir);
}

ReportData gather_report(const ReportOptions& o, Reporter& reporter) {
  const store::TileStore store = store::TileStore::open(o.store_dir);
  ReportData d;
  d.store_dir = store.dir();
  d.grid = store.grid();
  d.runs = store.runs();
  d.heights = store.heights();
  // Plan outputs first: they name the slot their routes were planned on.
  if (!o.plan_dir.empty()) d.plan = read_plan(o.plan_dir);
  read_validation_dir(o.validation_dir, d.validation, d.obs_validation);
  d.slot = choose_slot(store, o, d.plan);
  try {
    d.orbits = store.slot_orbits(d.slot.slot.id);
  } catch (const std::exception&) {
    d.notes.push_back(
        "The store was made by an older canyon: its slots' orbit sources are not "
        "recorded.");
  }
  reporter.info("slot " + d.slot.slot.id + ": reading the layers");
  planner::LayerOptions layer_options;
  layer_options.read_availability = true;  // maps of it where the store has [integrity] bands
  d.layers = planner::load_slot_layers(o.store_dir, d.slot.slot.start_utc, layer_options);
  add_job_parts(d, o, reporter);
  if (d.plan && !d.plan->routes.empty()) {
    const geo::CoordinateTransform to_store(geo::Crs::wgs84(),
                                            geo::Crs::from_user_input(d.layers.crs_wkt));
    std::set<std::string> other_slots;
    long elsewhere = 0;
    for (const auto& r : d.plan->routes) {
      if (r.slot != d.slot.slot.id) {
        other_slots.insert(r.slot);
        ++elsewhere;
        continue;
      }
      RouteXY rx{&r, {}};
      for (std::size_t k = 0; k < r.lon.size(); ++k) {
        const geo::XY p = to_store.apply({r.lon[k], r.lat[k]});
        rx.xy.push_back({p.x, p.y});
      }
      d.planners_seen.insert(r.planner);
      d.routes.push_back(std::move(rx));
    }
    if (elsewhere) {
      std::string slots;
      for (const auto& id : other_slots) slots += (slots.empty() ? "" : ", ") + id;
      // The tables are over every route of the plan; the maps show one slot's.
      d.notes.push_back(std::to_string(elsewhere) + " of " + std::to_string(d.plan->routes.size()) +
                        " routes of the plan were planned on other slots (" + slots +
                        "): the maps and along-route plots show slot " + d.slot.slot.id +
                        "'s only, the tables all of them (canyon report --slot for another)");
    }
  }
  for (const auto& u : store.expected_unit_rows(d.slot.slot.id)) {
    d.unit_compute_s += u.compute_s;
    d.unit_cells += u.cells;
    ++d.units;
  }
  return d;
}

}  // namespace canyon::report
