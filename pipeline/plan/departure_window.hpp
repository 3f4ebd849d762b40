#pragma once
// Best departure time: a request with a departure window is planned once per published slot
// overlapping the window (departing at the later of the window's and the slot's start), and
// the slot with the lowest P(h) of the proposed planner's chosen height wins (ties: the
// earliest). Without the proposed planner, the first planner's chosen d(h) decides.

#include <limits>
#include <string>
#include <vector>

#include "canyon/store/store_types.hpp"
#include "manifest.hpp"
#include "route_planner.hpp"

namespace canyon::planner {

struct DepartureExpansion {
  std::vector<Request> requests;    // what is planned: one per (request, candidate slot)
  std::vector<std::size_t> origin;  // index of the manifest request each one comes from
  std::size_t originals = 0;
};

// Requests without a window pass through unchanged. A window no published slot overlaps makes
// the request fail with that reason.
DepartureExpansion expand_departure_windows(const std::vector<Request>& requests,
                                            const std::vector<store::SlotState>& slots);

// The key a departure is chosen by (lower is better); +inf when the request failed.
double departure_key(const RequestResult& result);

// For every manifest request, the index (into the expansion) of the chosen candidate.
std::vector<std::size_t> choose_departures(const DepartureExpansion& expansion,
                                           const std::vector<RequestResult>& results);

}  // namespace canyon::planner
