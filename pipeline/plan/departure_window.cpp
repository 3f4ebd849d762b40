#include "departure_window.hpp"

#include <algorithm>

namespace canyon::planner {

DepartureExpansion expand_departure_windows(const std::vector<Request>& requests,
                                            const std::vector<store::SlotState>& slots) {
  DepartureExpansion out;
  out.originals = requests.size();
  for (std::size_t i = 0; i < requests.size(); ++i) {
    const Request& r = requests[i];
    if (!r.error.empty() || !r.departure_end_utc) {
      out.requests.push_back(r);
      out.origin.push_back(i);
      continue;
    }
    std::size_t added = 0;
    for (const auto& s : slots) {  // slot_states() lists slots by start time
      if (!s.published_version) continue;
      if (!(s.slot.start_utc < *r.departure_end_utc && r.departure_utc < s.slot.end_utc)) continue;
      Request c = r;
      c.departure_utc = std::max(r.departure_utc, s.slot.start_utc);
      out.requests.push_back(std::move(c));
      out.origin.push_back(i);
      ++added;
    }
    if (!added) {
      Request c = r;
      c.error = r.where + ": no published slot overlaps the departure window " + r.departure_utc +
                "/" + *r.departure_end_utc;
      out.requests.push_back(std::move(c));
      out.origin.push_back(i);
    }
  }
  return out;
}

double departure_key(const RequestResult& res) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (res.status != "ok") return kInf;
  const HeightRoute* first = nullptr;
  for (const auto& r : res.routes) {
    if (!r.chosen) continue;
    if (r.planner == PlannerKind::Proposed) return r.p;
    if (!first) first = &r;
  }
  return first ? first->distance_m : kInf;
}

std::vector<std::size_t> choose_departures(const DepartureExpansion& e,
                                           const std::vector<RequestResult>& results) {
  std::vector<std::size_t> chosen(e.originals, static_cast<std::size_t>(-1));
  for (std::size_t k = 0; k < e.requests.size(); ++k) {
    std::size_t& c = chosen[e.origin[k]];
    // Candidates are in slot order, so a strict '<' keeps the earliest of equal keys.
    if (c == static_cast<std::size_t>(-1) || departure_key(results[k]) < departure_key(results[c]))
      c = k;
  }
  return chosen;
}

}  // namespace canyon::planner
