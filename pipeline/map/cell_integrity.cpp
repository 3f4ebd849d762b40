#include "cell_integrity.hpp"

#include <algorithm>
#include <cmath>

#include "canyon/predict/predicted_bin.hpp"

namespace canyon::map {

LayerIntegrity::LayerIntegrity(const receiver::ErrorModel& model, const job::Integrity& settings,
                               std::size_t cells, std::size_t epochs, QuantileRule rule)
    : model_(model),
      budget_(settings.budget),
      alert_limit_m_(settings.alert_limit_m),
      epochs_(epochs),
      hpl_(cells, epochs, 0.95, rule),
      max_(cells, -1.f),
      within_(cells, 0) {}

void LayerIntegrity::add(std::size_t cell, const IntegritySky& sky,
                         const raytrace::SignalClass* cls, std::size_t stride,
                         const predict::SatelliteOutcome* outcomes, bool fix, Scratch& x) {
  if (!fix) return;
  x.key.clear();
  x.signals.clear();
  for (std::size_t s = 0; s < sky.el_rad.size(); ++s) {
    const predict::SatelliteOutcome& o = outcomes[s];
    if (!o.used) continue;
    const receiver::ErrorBin& bin =
        predict::predicted_bin(model_, cls[s * stride], sky.el_rad[s] * 180.0 / M_PI, o.cn0_dbhz);
    // The key: each used satellite and its bin (what the protection level depends on).
    const auto b = static_cast<std::uint32_t>(&bin - model_.bins.data());
    const auto id = static_cast<std::uint32_t>(s) << 16 | b;
    x.key.append(reinterpret_cast<const char*>(&id), sizeof id);
    x.signals.push_back(
        receiver::bounded_signal(bin, sky.az_rad[s], sky.el_rad[s], sky.systems[s]));
  }
  float hpl;
  if (const auto it = x.known.find(x.key); it != x.known.end()) {
    hpl = it->second;
    ++x.reused;
  } else {
    const receiver::ProtectionLevel pl = receiver::horizontal_protection_level(x.signals, budget_);
    hpl = pl.available ? static_cast<float>(pl.hpl_m) : NAN;
    if (x.known.size() > 200000) x.known.clear();  // a bound on the memory, not a policy
    x.known.emplace(x.key, hpl);
    ++x.computed;
  }
  if (std::isnan(hpl)) return;
  hpl_.add(cell, hpl);
  max_[cell] = std::max(max_[cell], hpl);
  if (hpl <= alert_limit_m_) ++within_[cell];
}

LayerIntegrity::Bands LayerIntegrity::bands(std::size_t cell, std::vector<float>& sorted,
                                            float nodata) const {
  Bands b{
      nodata, nodata,
      static_cast<float>(within_[cell]) / static_cast<float>(std::max<std::size_t>(1, epochs_))};
  if (hpl_.count(cell) == 0) return b;
  const std::span<const float> held = hpl_.held_sorted(cell, sorted);
  b.hpl_p95_m = static_cast<float>(hpl_.percentile(cell, held, 0.95));
  b.hpl_max_m = max_[cell];
  return b;
}

}  // namespace canyon::map
