#include "point_integrity.hpp"

#include <cmath>
#include <map>

#include "canyon/geo/ellipsoid.hpp"
#include "canyon/gnss/satellite.hpp"
#include "canyon/predict/predicted_bin.hpp"

namespace canyon::probe {

receiver::ProtectionLevel predicted_protection_level(const ProbeResult& r,
                                                     const receiver::ErrorModel& model,
                                                     const receiver::IntegrityBudget& budget) {
  std::vector<receiver::IntegritySignal> signals;
  std::map<char, int> clock;
  for (const ProbeSatellite& s : r.satellites) {
    if (!s.outcome.used) continue;
    const auto id = gnss::SatelliteId::parse(s.sat);
    const char letter = id ? static_cast<char>(id->system) : '?';
    const receiver::ErrorBin& bin =
        predict::predicted_bin(model, s.cls, s.el_deg, s.outcome.cn0_dbhz);
    const int idx = clock.emplace(letter, static_cast<int>(clock.size())).first->second;
    signals.push_back(
        receiver::bounded_signal(bin, s.az_deg * geo::kDegToRad, s.el_deg * geo::kDegToRad, idx));
  }
  return receiver::horizontal_protection_level(signals, budget);
}

}  // namespace canyon::probe
