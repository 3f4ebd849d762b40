#pragma once
// What the HTML report shows, gathered as typed data from the store, the plan outputs and the
// job (report_data.cpp) before anything is drawn or written (report_html.cpp).

#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "canyon/city/city_model.hpp"
#include "canyon/core/reporter.hpp"
#include "canyon/store/store_types.hpp"
#include "map_image.hpp"
#include "obs_validation_section.hpp"
#include "plan_outputs.hpp"
#include "report_builder.hpp"
#include "slot_layers.hpp"
#include "svg_plot.hpp"
#include "validation_section.hpp"

namespace canyon::report {

// A route of the plan in the store's CRS.
struct RouteXY {
  const PlannedRoute* route = nullptr;
  std::vector<XY> xy;
};

// Table 3: means over the requests of each planner's chosen route.
struct PlannerMeans {
  std::string planner;
  int requests = 0, with_error = 0;
  double distance_m = 0, error_m = NAN, cp = 0;
};

struct PlanSection {
  std::vector<MetricsRow> rows;
  std::vector<PlannedRoute> routes;
  std::vector<std::string> ids;  // requests, in the order of metrics.csv
  std::vector<PlannerMeans> table3;
  // The plan's comparisons (plan_comparison.hpp) and ka sweep, as written; empty without them.
  CsvRows comparison, paired, ka_sweep;
  long failed_requests = 0;  // with a failed planner or height
};

struct ReceiverSection {
  std::string correlator;
  double spacing_chips = 0, attenuation_db = 0;
  Series in_phase, out_of_phase;  // the envelope in metres against the extra path
  std::vector<SkyPoint> sky;
  double mask_deg = 0;
  int above_mask = 0;
  std::map<char, int> per_system;
};

struct RunFacts {
  std::vector<std::pair<std::string, std::string>> rows;  // label, HTML value
};

struct ReportData {
  std::string store_dir;  // absolute
  store::GridDefinition grid;
  std::vector<store::HeightDef> heights;
  store::SlotState slot;
  planner::SlotLayers layers;
  std::vector<MapFootprint> footprints;  // inside the mapped extent (needs the job)
  std::optional<PlanSection> plan;
  std::vector<RouteXY> routes;  // the plan's routes on this slot
  std::set<std::string> planners_seen;
  std::optional<ReceiverSection> receiver;      // needs the job
  std::optional<ValidationSection> validation;  // --validation DIR of validate --sites/--store
  std::optional<ObsValidationSection> obs_validation;  // --validation DIR of validate --obs
  std::vector<store::RunRecord> runs;
  std::vector<store::SlotOrbit> orbits;  // the slot's orbit sources (empty: not recorded)
  double unit_compute_s = 0;
  long unit_cells = 0, units = 0;
  std::vector<std::string> notes;  // parts left out and why
};

// Reads a `canyon validate` output directory into the section its kind needs (--obs: `obs`,
// --sites or --store: `sites`); nothing for an empty `dir`.
void read_validation_dir(const std::string& dir, std::optional<ValidationSection>& sites,
                         std::optional<ObsValidationSection>& obs);

// The building outlines the report's maps draw, inside the layers' extent: each building's
// footprint, and one outline per decomposed LoD2 solid (the union of its columns).
std::vector<MapFootprint> footprints_in(const city::CityModel& model,
                                        const planner::SlotLayers& layers);

// Throws std::runtime_error / InputError naming the file at fault.
ReportData gather_report(const ReportOptions& options, Reporter& reporter);

}  // namespace canyon::report
