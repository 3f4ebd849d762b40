#pragma once
// The planners a batch can run. Their names are the CLI's --planner values and the `planner`
// column of the plan's outputs (a contract: README, "canyon plan").

#include <string>
#include <vector>

namespace canyon::planner {

enum class PlannerKind {
  Proposed,      // A* with the CP cost, height by P(h) (the paper's)
  Conventional,  // A* on distance only (obstacles), shortest d(h)
  Potential,     // artificial potential field, shortest d(h)
  Proposed3d,    // the proposed cost over the whole layer stack (--3d)
};

const char* to_string(PlannerKind k);
// "proposed" | "conventional" | "potential" | "proposed-3d"; throws std::invalid_argument.
PlannerKind planner_from_string(const std::string& name);
// The planners of a batch by default, in output order.
const std::vector<PlannerKind>& batch_planners();

}  // namespace canyon::planner
