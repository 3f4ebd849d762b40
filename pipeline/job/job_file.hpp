#pragma once
// Map job files (TOML; format in schemas/job.md). Parsing checks every key and type and reports
// the file, line and key of the first problem; validate_job() then checks the job against its
// inputs (files exist, the area overlaps the buildings, every slot has enough satellites).

#include <string>
#include <vector>

#include "canyon/city/city_model.hpp"
#include "canyon/city/contact_points.hpp"
#include "canyon/core/choices.hpp"
#include "canyon/core/percentile.hpp"
#include "canyon/geo/time.hpp"
#include "canyon/receiver/protection_level.hpp"
#include "canyon/receiver/receiver_settings.hpp"
#include "canyon/store/error_statistic.hpp"
#include "canyon/store/store_types.hpp"

namespace canyon::job {

// What a grid's heights are above. Ground: the local ground (layers follow the terrain);
// geoid or ellipsoid: fixed altitudes (cells whose ground reaches the layer are obstacles).
enum class HeightsReference { Ground, Geoid, Ellipsoid };
inline constexpr std::array<Choice<HeightsReference>, 3> kHeightsReferences{{
    {HeightsReference::Ground, "ground"},
    {HeightsReference::Geoid, "geoid"},
    {HeightsReference::Ellipsoid, "ellipsoid"},
}};

struct Area {
  double min_x = 0, min_y = 0, max_x = 0, max_y = 0;  // in `crs`
  std::string crs = "EPSG:4326";
  std::string working_crs = "auto";  // metric CRS for the grid; auto = UTM zone of the area
};

struct Grid {
  double resolution_m = 2.0;
  int tile_size_cells = 256;
  std::vector<double> heights_m;  // strictly increasing, in `heights_reference`
  HeightsReference heights_reference = HeightsReference::Ground;
  // Buildings within this distance of a tile are part of its scene; < 0 = auto (the exact reach
  // of blocking and reflections above the mask, see map_layout.hpp).
  double halo_m = -1;
};

struct Contact {
  city::ContactMethod method = city::ContactMethod::ExactWalls;
  // The error statistic over a slot's epochs whose radius the contact points are counted in.
  store::ErrorStatistic error_stat = store::ErrorStatistic::P95;
};

// [integrity]: protection levels per cell and epoch (receiver/protection_level.hpp) from the
// error model the receiver names, and the alert limit the availability band counts against.
struct Integrity {
  bool enabled = false;  // the table is present
  receiver::IntegrityBudget budget;
  double alert_limit_m = 50;
};

// Where a slot's epochs fall within their strata (the slot cut into equal steps, one epoch
// each): at each step's start (canyon before Issue 41), at its middle (the midpoint rule, the
// default), or at a reproducible pseudo-random instant of it (stratified sampling with jitter,
// seeded by the slot's start and the step's index, so re-runs and shards trace the same epochs).
enum class EpochPlacement { Start, Centred, Stratified };
inline constexpr std::array<Choice<EpochPlacement>, 3> kEpochPlacements{{
    {EpochPlacement::Start, "start"},
    {EpochPlacement::Centred, "centred"},
    {EpochPlacement::Stratified, "stratified"},
}};

struct TimeWindow {
  geo::GpsTime start, end;
  double slot_minutes = 60;
  int epochs_per_slot = 4;
  double epoch_step_s = 0;  // > 0: epochs every this many seconds instead of epochs_per_slot
  EpochPlacement placement = EpochPlacement::Centred;  // the job file's default too
  // How a slot's percentiles read its epochs: as samples at the strata's starts (type 7, as
  // before Issue 41) or as each standing for its stratum's share of the slot (type 5).
  QuantileRule quantile_rule() const {
    return placement == EpochPlacement::Start ? QuantileRule::Linear : QuantileRule::Midpoint;
  }
};

struct Job {
  std::string path;  // the job file
  std::string name;
  Area area;
  Grid grid;
  TimeWindow time;
  std::vector<std::string> building_files;  // resolved relative to the job file's directory
  std::string height_attribute;
  // [terrain] (a DEM, its vertical reference, the geoid grid) and [buildings]
  // vertical_reference; no DEM: the buildings' base elevations, else flat.
  city::TerrainOptions terrain;
  std::vector<std::string> navigation_files;
  // [navigation] extrapolate_hours: broadcast records propagated up to this far past their
  // validity (0: off), see gnss::NavigationSet.
  double extrapolate_hours = 0;
  // [receiver]: a named profile (datasets/receiver_profiles.toml, or `profiles_file`) gives
  // the defaults of every setting; keys set in the job override it. No profile: the paper's.
  receiver::ReceiverSettings receiver;
  std::string receiver_profile;
  // The pseudorange error model (receiver/error_model.hpp) of the receiver: [receiver]
  // error_model, else the profile's (profiles_file); resolved, "" for none.
  std::string error_model;
  Integrity integrity;
  Contact contact;
  std::string store;  // output store directory

  struct Slot {
    geo::GpsTime start, end;
    std::vector<geo::GpsTime> epochs;  // evenly inside the slot, first at its start
  };
  std::vector<Slot> slots() const;
};

// Throws InputError naming the file, the line and the key. `navigation.files` entries that are
// directories or globs are expanded (sorted); an entry that matches nothing is an error.
Job read_job(const std::string& path);

// The job's grid in its metric working CRS: the area's bounds transformed there, the origin
// snapped down to a multiple of the resolution (so grids of different jobs align), cell counts.
struct WorkingArea {
  std::string crs;  // "EPSG:nnnn" or the CRS's name
  std::string crs_wkt;
  int epsg = 0;
  double min_x = 0, min_y = 0, max_x = 0, max_y = 0;  // the area, in the working CRS
  double origin_x = 0, origin_y = 0;                  // lower-left corner of cell (0, 0)
  long cells_x = 0, cells_y = 0;
  long tiles_x = 0, tiles_y = 0;
  // Area centre in WGS 84 (lon, lat), where the sky is computed.
  double centre_lon = 0, centre_lat = 0;
};
WorkingArea working_area(const Job& job);

// How the job's building sources (and terrain) load into its working CRS.
city::LoadOptions city_load_options(const Job& job, const WorkingArea& area);

// The grid a store made by this job records (and must hold to be reused by it): the working
// area's CRS, origin, resolution, tile size and cell counts.
store::GridDefinition store_grid(const Job& job, const WorkingArea& area);
store::GridDefinition store_grid(const Job& job);

// Checks the job against its inputs before any work: building and navigation files load, the area
// overlaps the buildings' extent, and every epoch of every slot has at least 4 satellites above
// the mask at the area's centre. Throws InputError with the file and what is wrong.
struct JobSummary {
  std::string working_crs;
  double width_m = 0, height_m = 0;
  long cells_x = 0, cells_y = 0, tiles = 0;
  std::size_t slots = 0, heights = 0, units = 0;       // units = tiles x slots x heights
  std::size_t min_satellites = 0, max_satellites = 0;  // above the mask over all epochs
  std::size_t buildings = 0, raised = 0;
  std::string ground;  // the ground's source and description (city::Terrain)
  double ground_min_m = 0, ground_max_m = 0;
  double pairs = 0;  // (cell, satellite) evaluations of the whole job, all epochs and heights
};
JobSummary validate_job(const Job& job);

}  // namespace canyon::job
