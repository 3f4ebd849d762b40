#pragma once
// The files `canyon plan` writes, streamed request by request (a batch of any size holds only
// the requests in hand) into temporary files renamed into place by finish(), so a batch that
// fails midway leaves the previous outputs as they were: routes.geojson (the chosen 3D route per
// request and planner), metrics.csv (every request x planner x height), and with the options that
// make them smoothing.csv (--smooth), compare3d.csv (--3d) and departures.csv (departure windows);
// at the end comparison.csv and paired.csv (plan_comparison.hpp) from every request's figures.
// Column names are a contract (README, schemas); new columns go at the end. Cells through
// canyon/core/csv.hpp (quoting, formula-injection guard).

#include <memory>
#include <sstream>
#include <string>

#include "canyon/core/reporter.hpp"
#include "canyon/geo/crs.hpp"
#include "manifest.hpp"
#include "mission_files.hpp"
#include "route_planner.hpp"
#include "slot_layers.hpp"

namespace canyon::planner {

class PlanWriter {
 public:
  // Creates `dir`; the optional files are kept only when asked for and, for departures.csv,
  // when a request had a window.
  // `planners`: those the batch runs (comparison.csv and paired.csv compare them). `mission`:
  // the ground-control files of each chosen route, in dir/missions/ (mission_files.hpp), each
  // written atomically as its request is done. What the files leave out and why (no geoid, no
  // missions) goes to `reporter` as a warning, once. `availability`: planned with an alert
  // limit, so metrics.csv and comparison.csv end with a mean_availability column and the
  // routes carry it (otherwise the files are as before the alert limit).
  PlanWriter(const std::string& dir, bool smoothing, bool compare3d,
             const std::vector<PlannerKind>& planners, Reporter& reporter,
             const MissionOptions& mission = {}, bool availability = false);
  ~PlanWriter();  // without finish(): the temporary files are removed

  // One planned request (the chosen candidate of a windowed one). `layers` and `to_wgs` are
  // null when the request never got a slot.
  void add_result(const RequestResult& result, const SlotLayers* layers,
                  const geo::CoordinateTransform* to_wgs, const Endpoints& ends);
  // One candidate slot of a windowed request, `chosen` if it won.
  void add_departure(const Request& candidate, const RequestResult& result,
                     const std::string& slot_id, bool chosen);

  // Renames the files into place.
  void finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace canyon::planner
