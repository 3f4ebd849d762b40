#include "planner_kind.hpp"

#include <iterator>
#include <stdexcept>

namespace canyon::planner {

namespace {
// Indexed by PlannerKind.
constexpr const char* kNames[] = {"proposed", "conventional", "potential", "proposed-3d"};
}  // namespace

const char* to_string(PlannerKind k) {
  return kNames[static_cast<int>(k)];
}

PlannerKind planner_from_string(const std::string& name) {
  for (int k = 0; k < static_cast<int>(std::size(kNames)); ++k)
    if (name == kNames[k]) return static_cast<PlannerKind>(k);
  throw std::invalid_argument("unknown planner '" + name +
                              "' (proposed, conventional, potential, proposed-3d)");
}

const std::vector<PlannerKind>& batch_planners() {
  static const std::vector<PlannerKind> all = {PlannerKind::Proposed, PlannerKind::Conventional,
                                               PlannerKind::Potential};
  return all;
}

}  // namespace canyon::planner
