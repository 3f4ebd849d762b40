#pragma once
// The plan stage (`canyon plan`): every request of a manifest over a store's published slots,
// each planned by every planner on every height layer (route_planner.hpp), with the slots
// loaded once each, depots served by shared shortest-path trees, ALT landmarks for large
// batches, requests planned in parallel. The manifest is read and planned in chunks sized so
// that the slots, the trees and a chunk's results stay within the memory bound, and the outputs
// are streamed (plan_writer.hpp): a batch of any length plans in bounded memory. One bad
// request fails that request, not the batch.

#include <functional>
#include <string>
#include <vector>

#include "canyon/core/reporter.hpp"
#include "mission_files.hpp"
#include "route_planner.hpp"
#include "slot_layers.hpp"

namespace canyon::planner {

struct PlanBatchOptions {
  std::string store, manifest, out;
  PlannerOptions planner;
  LayerOptions layers;      // clearance, memory bound (searchers and landmarks are set here)
  int shared_tree_min = 8;  // endpoints shared by this many requests get a tree; 0 = never
  int landmarks = 8;        // ALT landmarks per layer (batches of >= 32 requests); 0 = none
  MissionOptions mission;   // ground-control files per chosen route (none by default)
};

struct PlanBatchOutcome {
  std::size_t manifest_requests = 0;
  long failed = 0;
};

// `on_result` sees each manifest request's result once, in manifest order (for a departure
// window, the chosen slot's). Throws InputError for a manifest that cannot be read at all (a
// bad header), std::runtime_error when the store cannot be read or the outputs written.
PlanBatchOutcome run_plan_batch(const PlanBatchOptions& options, Reporter& reporter,
                                const std::function<void(const RequestResult&)>& on_result = {});

}  // namespace canyon::planner
