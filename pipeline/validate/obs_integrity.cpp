#include "obs_integrity.hpp"

#include <cmath>

#include "canyon/receiver/position_fix.hpp"

namespace canyon::validate {

EpochIntegrity epoch_integrity(const EpochResiduals& r,
                               const std::map<std::string, PredictedSignal>& predicted,
                               const geo::Ecef& truth, const receiver::ErrorModel& model,
                               const receiver::IntegrityBudget& budget,
                               const receiver::ReceiverModel& receiver) {
  std::vector<receiver::FixMeasurement> m;
  std::vector<receiver::IntegritySignal> signals;
  std::map<char, int> system_index;
  for (const SignalResidual& x : r.signals) {
    if (!std::isfinite(x.corrected_m)) continue;
    if (std::isfinite(x.cn0_dbhz) && !receiver.usable(x.cn0_dbhz)) continue;
    const auto p = predicted.find(x.sat.to_string());
    const PredictedSignal s =
        p == predicted.end() ? PredictedSignal{receiver::ErrorClass::Nlos, NAN} : p->second;
    const receiver::ErrorBin& bin = model.bound(s.cls, x.el_deg, s.cn0_dbhz);
    const char letter = static_cast<char>(x.sat.system);
    const int idx =
        system_index.emplace(letter, static_cast<int>(system_index.size())).first->second;
    m.push_back({x.satellite, idx, x.corrected_m, 1.0 / (bin.sigma_m * bin.sigma_m)});
    signals.push_back(
        receiver::bounded_signal(bin, x.az_deg * geo::kDegToRad, x.el_deg * geo::kDegToRad, idx));
  }
  EpochIntegrity out;
  out.signals = static_cast<int>(m.size());
  receiver::FixOptions o;
  o.clock = receiver::ClockMode::Estimated;
  const receiver::Fix fix = receiver::solve_fix(truth, m, o);
  if (!fix.ok) return out;
  out.fix = true;
  out.h_error_m = std::hypot(fix.error_enu.x(), fix.error_enu.y());
  out.pl = receiver::horizontal_protection_level(signals, budget);
  return out;
}

}  // namespace canyon::validate
