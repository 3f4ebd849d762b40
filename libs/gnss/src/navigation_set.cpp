#include "canyon/gnss/navigation_set.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

namespace canyon::gnss {
namespace {

// Neighbours further apart than this are not compared: extrapolating a broadcast orbit far
// beyond its fit interval would itself exceed the threshold.
double comparison_window(const Ephemeris& e) {
  return std::holds_alternative<GlonassEphemeris>(e) ? 3600.0 : 4 * 3600.0;
}

std::string hours(double seconds) {
  char out[32];
  std::snprintf(out, sizeof out, "%.2f h", seconds / 3600.0);
  return out;
}

}  // namespace

std::string_view to_string(OrbitSource source) {
  switch (source) {
    case OrbitSource::Sp3:
      return "sp3";
    case OrbitSource::Sp3Predicted:
      return "sp3-predicted";
    case OrbitSource::Broadcast:
      return "ephemeris";
    case OrbitSource::Extrapolated:
      return "extrapolated";
    default:
      return "almanac";
  }
}

void NavigationSet::add(std::vector<Ephemeris> records, const std::string& file) {
  for (auto& r : records) {
    const SatelliteId sat = satellite_of(r);
    ephemerides_[sat].push_back(Entry{std::move(r), file});
  }
  finalized_ = false;
}

void NavigationSet::add(const std::vector<Almanac>& almanacs, const std::string& file) {
  for (const auto& a : almanacs) almanacs_[a.sat].push_back(Entry{to_kepler(a), file});
  finalized_ = false;
}

void NavigationSet::add(const Sp3File& sp3) {
  for (const auto& [sat, samples] : sp3.samples)
    sp3_[sat].push_back(Sp3Track{sat, sp3.path, sp3.interval_s, samples});
  finalized_ = false;
}

SatelliteState NavigationSet::Selection::evaluate(geo::GpsTime t) const {
  if (!sp3) return gnss::evaluate(*record, t);
  SatelliteState s = interpolate(*sp3, t);
  if (std::isnan(s.clock_s) && record) s.clock_s = gnss::evaluate(*record, t).clock_s;
  return s;
}

void NavigationSet::finalize() {
  screened_.clear();
  screened_count_.clear();
  for (auto* table : {&ephemerides_, &almanacs_}) {
    for (auto& [sat, entries] : *table) {
      std::stable_sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
        return reference_epoch(a.record) < reference_epoch(b.record);
      });
      // Merged broadcast files repeat records; I/NAV and F/NAV share orbits.
      std::vector<Entry> unique;
      for (auto& e : entries) {
        const geo::GpsTime t = reference_epoch(e.record);
        bool duplicate = false;
        for (auto it = unique.rbegin(); it != unique.rend() && reference_epoch(it->record) == t;
             ++it) {
          if (is_healthy(it->record) == is_healthy(e.record) &&
              (evaluate(it->record, t).position - evaluate(e.record, t).position).norm() < 1.0) {
            duplicate = true;
            break;
          }
        }
        if (!duplicate) unique.push_back(std::move(e));
      }
      entries = std::move(unique);
    }
  }
  for (auto& [sat, entries] : ephemerides_) screen(entries);
  auto max_validity = [](const std::map<SatelliteId, std::vector<Entry>>& table,
                         std::map<SatelliteId, double>& out) {
    out.clear();
    for (const auto& [sat, entries] : table) {
      double m = 0;
      for (const auto& e : entries) m = std::max(m, validity_of(e.record));
      out[sat] = m;
    }
  };
  max_validity(ephemerides_, max_validity_ephemeris_);
  max_validity(almanacs_, max_validity_almanac_);
  screen_sp3();
  finalized_ = true;
}

void NavigationSet::screen_sp3() {
  for (auto& [sat, tracks] : sp3_) {
    const auto e = ephemerides_.find(sat);
    if (e == ephemerides_.end()) continue;  // nothing to check it against
    const double validity = max_validity_ephemeris_.at(sat);
    for (Sp3Track& track : tracks) {
      std::vector<Sp3Sample> kept;
      for (Sp3Sample& sample : track.samples) {
        const Entry* b = nearest_healthy(e->second, validity, sample.time, true);
        const double off =
            b ? (evaluate(b->record, sample.time).position - sample.position).norm() : 0.0;
        if (!(off <= kConsistencyThreshold)) {
          char why[160];
          std::snprintf(why, sizeof why,
                        "SP3 sample disagrees with the broadcast orbit by %.0f km (> %.0f km)",
                        off / 1e3, kConsistencyThreshold / 1e3);
          screened_.push_back(ScreenedRecord{sat, sample.time, track.file, 0, why});
          ++screened_count_[sat];
          continue;
        }
        kept.push_back(sample);
      }
      track.samples = std::move(kept);
    }
  }
}

void NavigationSet::screen(std::vector<Entry>& entries) {
  if (entries.empty() || std::holds_alternative<SbasEphemeris>(entries.front().record)) return;
  const std::size_t n = entries.size();
  std::vector<bool> reject(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    const geo::GpsTime ti = reference_epoch(entries[i].record);
    const double window = comparison_window(entries[i].record);
    const Eigen::Vector3d pi = evaluate(entries[i].record, ti).position;
    // The nearest distinct epoch on each side.
    std::vector<std::size_t> neighbours;
    for (std::size_t j = i; j-- > 0;) {
      const double dt = ti - reference_epoch(entries[j].record);
      if (dt > 0) {
        if (dt <= window) neighbours.push_back(j);
        break;
      }
    }
    for (std::size_t j = i + 1; j < n; ++j) {
      const double dt = reference_epoch(entries[j].record) - ti;
      if (dt > 0) {
        if (dt <= window) neighbours.push_back(j);
        break;
      }
    }
    if (neighbours.size() < 2) continue;
    double closest = 1e300;
    for (std::size_t j : neighbours) {
      closest = std::min(closest, (evaluate(entries[j].record, ti).position - pi).norm());
    }
    if (closest > kConsistencyThreshold) {
      reject[i] = true;
      char why[160];
      std::snprintf(why, sizeof why,
                    "orbit disagrees with the neighbouring records by %.0f km (> %.0f km)",
                    closest / 1e3, kConsistencyThreshold / 1e3);
      screened_.push_back(ScreenedRecord{satellite_of(entries[i].record), ti, entries[i].file,
                                         line_of(entries[i].record), why});
      ++screened_count_[satellite_of(entries[i].record)];
    }
  }
  std::vector<Entry> kept;
  for (std::size_t i = 0; i < n; ++i) {
    if (!reject[i]) kept.push_back(std::move(entries[i]));
  }
  entries = std::move(kept);
}

const NavigationSet::Entry* NavigationSet::nearest_healthy(const std::vector<Entry>& entries,
                                                           double window, geo::GpsTime t,
                                                           bool within_validity) {
  auto it = std::lower_bound(
      entries.begin(), entries.end(), t - window,
      [](const Entry& e, geo::GpsTime x) { return reference_epoch(e.record) < x; });
  const Entry* best = nullptr;
  double best_gap = 0;
  for (; it != entries.end(); ++it) {
    const double signed_gap = reference_epoch(it->record) - t;
    if (signed_gap > window) break;
    if (!is_healthy(it->record)) continue;
    const double gap = std::abs(signed_gap);
    if (within_validity && gap > validity_of(it->record)) continue;
    // Ties (same distance before and after) go to the later record: the newer upload.
    if (!best || gap <= best_gap) {
      best = &*it;
      best_gap = gap;
    }
  }
  return best;
}

double NavigationSet::extrapolation_limit(const SatelliteId& sat) const {
  switch (sat.system) {
    case System::GLONASS:
      return std::min(extrapolate_s_, kGlonassExtrapolationLimit);
    case System::SBAS:  // a GEO's 6-minute state vector: not a model to propagate
      return 0.0;
    default:
      return extrapolate_s_;
  }
}

std::optional<NavigationSet::Selection> NavigationSet::select(const SatelliteId& sat,
                                                              geo::GpsTime t) const {
  if (!finalized_) throw std::logic_error("NavigationSet::select before finalize()");
  if (auto it = sp3_.find(sat); it != sp3_.end()) {
    // Observed samples before predicted ones; among equals, the later file (a newer product).
    const Sp3Track* best = nullptr;
    bool best_predicted = true;
    for (const Sp3Track& track : it->second) {
      if (sp3_gap(track, t)) continue;
      const bool predicted = sp3_predicted(track, t);
      if (!best || (best_predicted && !predicted) || predicted == best_predicted) {
        best = &track;
        best_predicted = predicted;
      }
    }
    if (best) {
      const Ephemeris* clock = nullptr;
      if (auto e = ephemerides_.find(sat); e != ephemerides_.end())
        if (const Entry* n = nearest_healthy(e->second, max_validity_ephemeris_.at(sat), t, true))
          clock = &n->record;
      return Selection{clock, best_predicted ? OrbitSource::Sp3Predicted : OrbitSource::Sp3,
                       sp3_age_s(*best, t, best_predicted), best};
    }
  }
  if (auto it = ephemerides_.find(sat); it != ephemerides_.end()) {
    if (const Entry* e = nearest_healthy(it->second, max_validity_ephemeris_.at(sat), t, true)) {
      return Selection{&e->record, OrbitSource::Broadcast, t - reference_epoch(e->record)};
    }
    if (const double limit = extrapolation_limit(sat); limit > 0) {
      if (const Entry* e = nearest_healthy(it->second, limit, t, false)) {
        return Selection{&e->record, OrbitSource::Extrapolated, t - reference_epoch(e->record)};
      }
    }
  }
  if (auto it = almanacs_.find(sat); it != almanacs_.end()) {
    if (const Entry* e = nearest_healthy(it->second, max_validity_almanac_.at(sat), t, true)) {
      return Selection{&e->record, OrbitSource::Almanac, t - reference_epoch(e->record)};
    }
  }
  return std::nullopt;
}

std::optional<SatelliteState> NavigationSet::state(const SatelliteId& sat, geo::GpsTime t,
                                                   OrbitSource* source) const {
  const auto chosen = select(sat, t);
  if (!chosen) return std::nullopt;
  if (source) *source = chosen->source;
  return chosen->evaluate(t);
}

std::string NavigationSet::unavailable_reason(const SatelliteId& sat, geo::GpsTime t) const {
  std::size_t total = 0, healthy = 0;
  double nearest_gap = -1;
  for (const auto* table : {&ephemerides_, &almanacs_}) {
    auto it = table->find(sat);
    if (it == table->end()) continue;
    for (const auto& e : it->second) {
      ++total;
      if (!is_healthy(e.record)) continue;
      ++healthy;
      const double gap = std::abs(t - reference_epoch(e.record));
      if (nearest_gap < 0 || gap < nearest_gap) nearest_gap = gap;
    }
  }
  std::string reason;
  std::string sp3_reason;
  if (auto it = sp3_.find(sat); it != sp3_.end()) {
    for (const Sp3Track& track : it->second)
      if (const auto why = sp3_gap(track, t)) sp3_reason = *why + "; ";
  }
  if (total == 0 && screened_count_.count(sat) == 0)
    return sp3_reason.empty() ? "no records" : sp3_reason + "no broadcast records";
  reason = sp3_reason;
  if (healthy == 0) {
    reason += "all " + std::to_string(total) + " records unhealthy";
  } else {
    reason += "nearest healthy record " + hours(nearest_gap) + " away, beyond its validity";
    const double limit = extrapolation_limit(sat);
    if (limit > 0) {
      reason += " and the " + hours(limit) + " extrapolation limit";
    } else if (extrapolate_s_ > 0) {
      reason += " (" + std::string(sat.system == System::SBAS ? "SBAS" : "this system") +
                " is not extrapolated)";
    } else {
      reason += " (extrapolation is off)";
    }
  }
  if (auto it = screened_count_.find(sat); it != screened_count_.end()) {
    reason += "; " + std::to_string(it->second) + " inconsistent record(s) screened out";
  }
  return reason;
}

std::vector<SatelliteId> NavigationSet::satellites() const {
  std::set<SatelliteId> all;
  for (const auto& [sat, _] : ephemerides_) all.insert(sat);
  for (const auto& [sat, _] : almanacs_) all.insert(sat);
  for (const auto& [sat, _] : screened_count_) all.insert(sat);
  for (const auto& [sat, _] : sp3_) all.insert(sat);
  return {all.begin(), all.end()};
}

std::map<SatelliteId, double> NavigationSet::orbit_radii() const {
  std::map<SatelliteId, double> out;
  for (const auto& [sat, tracks] : sp3_)
    for (const Sp3Track& track : tracks)
      if (!track.samples.empty()) out[sat] = track.samples.front().position.norm();
  for (const auto* table : {&ephemerides_, &almanacs_}) {
    for (const auto& [sat, entries] : *table) {
      if (out.count(sat)) continue;
      for (const auto& e : entries) {
        if (!is_healthy(e.record)) continue;
        out[sat] = evaluate(e.record, reference_epoch(e.record)).position.norm();
        break;
      }
    }
  }
  return out;
}

std::size_t NavigationSet::ephemeris_count() const {
  std::size_t n = 0;
  for (const auto& [_, v] : ephemerides_) n += v.size();
  return n;
}

std::size_t NavigationSet::almanac_count() const {
  std::size_t n = 0;
  for (const auto& [_, v] : almanacs_) n += v.size();
  return n;
}

}  // namespace canyon::gnss
