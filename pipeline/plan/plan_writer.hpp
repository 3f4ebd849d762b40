#pragma once
// The files `canyon plan` writes, collected request by request and written atomically at the
// end: routes.geojson (the chosen 3D route per request and planner), metrics.csv (every
// request x planner x height), and with the options that make them smoothing.csv (--smooth),
// compare3d.csv (--3d) and departures.csv (departure windows). Column names are a contract
// (README, schemas); new columns go at the end. Cells through canyon/core/csv.hpp (quoting,
// formula-injection guard).

#include <memory>
#include <sstream>
#include <string>

#include "canyon/geo/crs.hpp"
#include "manifest.hpp"
#include "route_planner.hpp"
#include "slot_layers.hpp"

namespace canyon::planner {

class PlanWriter {
 public:
  PlanWriter();
  ~PlanWriter();

  // One planned request (the chosen candidate of a windowed one). `layers` and `to_wgs` are
  // null when the request never got a slot.
  void add_result(const RequestResult& result, const SlotLayers* layers,
                  const geo::CoordinateTransform* to_wgs, const Endpoints& ends);
  // One candidate slot of a windowed request, `chosen` if it won.
  void add_departure(const Request& candidate, const RequestResult& result,
                     const std::string& slot_id, bool chosen);

  // Writes the files into `dir` (created); the optional ones only when asked for and, for
  // departures.csv, when a request had a window.
  void write(const std::string& dir, bool smoothing, bool compare3d) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace canyon::planner
