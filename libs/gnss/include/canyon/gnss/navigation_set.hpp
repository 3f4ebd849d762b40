#pragma once
// All navigation data loaded for a job: broadcast ephemerides and almanacs from any number of
// files, screened and indexed per satellite. Immutable after finalize(): every const member is
// thread-safe.
//
// Selection rule for a satellite at time t, the most precise source first: an SP3 file's
// samples interpolated to t ("sp3", or "sp3-predicted" where the window holds predicted
// samples: an ultra-rapid file's second half), where they cover t without a gap; failing that,
// the broadcast record nearest in time (by toe, tb or t0) among healthy, consistent records
// whose validity covers t; failing that, with
// extrapolation on (set_extrapolation_hours), the nearest healthy, consistent record at most
// that many hours away, propagated by its own model ("extrapolated"; GLONASS at most
// kGlonassExtrapolationLimit away, SBAS never); failing that, the nearest healthy almanac
// within its validity; failing that, none (with a reason).
//
// Screening: health flags are not enough. A record can be flagged healthy and still describe
// another orbit (the shared 2010-07-01 file has a "healthy" PRN 01 record ~20,000 km off).
// Each record is compared with its nearest neighbours in time of the same satellite (healthy or
// not: unhealthy records still describe the orbit): if it disagrees by more than
// kConsistencyThreshold with at least two neighbours that exist, and with all of them, it is
// screened out and reported.

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "canyon/gnss/almanac.hpp"
#include "canyon/gnss/atmosphere.hpp"
#include "canyon/gnss/ephemeris.hpp"
#include "canyon/gnss/orbit.hpp"
#include "canyon/gnss/sp3.hpp"

namespace canyon::gnss {

// In order of precision; printed as "sp3", "sp3-predicted", "ephemeris", "extrapolated" and
// "almanac".
enum class OrbitSource { Sp3, Sp3Predicted, Broadcast, Extrapolated, Almanac };
std::string_view to_string(OrbitSource source);

struct ScreenedRecord {
  SatelliteId sat;
  geo::GpsTime epoch;
  std::string file;
  int line = 0;
  std::string reason;
};

class NavigationSet {
 public:
  static constexpr double kConsistencyThreshold = 5000.0;  // [m]
  // GLONASS records are integrated (ICD Appendix A.3.1.2) with the luni-solar acceleration held
  // at its value at tb; its ~5e-6 m/s^2 alone puts a record 0.5 km off after 4 h
  // (a t^2 / 2) and it grows quadratically, so GLONASS is not extrapolated beyond 4 h.
  static constexpr double kGlonassExtrapolationLimit = 4 * 3600.0;  // [s]

  // Extrapolation of broadcast records past their validity, up to `hours` (0: off, the default).
  void set_extrapolation_hours(double hours) { extrapolate_s_ = hours * 3600.0; }
  double extrapolation_hours() const { return extrapolate_s_ / 3600.0; }

  void add(std::vector<Ephemeris> records, const std::string& file);
  void add(const std::vector<Almanac>& almanacs, const std::string& file);
  void add(const Sp3File& sp3);
  // Sorts, removes duplicates (same satellite and epoch, same orbit within 1 m) and screens.
  void finalize();

  struct Selection {
    // The broadcast record or almanac; for an SP3 source, the broadcast record valid at t that
    // gives the clock where the SP3 has none (or null).
    const Ephemeris* record;
    OrbitSource source;
    // t minus the record's reference epoch (toe, tb, t0 or the almanac's toa); for SP3, t minus
    // the sample before it, or for sp3-predicted minus the track's last observed sample.
    double age_s;
    const Sp3Track* sp3 = nullptr;  // the SP3 samples, for an SP3 source
    // The state at t (close to the time it was selected for: light-time iterations).
    SatelliteState evaluate(geo::GpsTime t) const;
  };
  std::optional<Selection> select(const SatelliteId& sat, geo::GpsTime t) const;
  std::optional<SatelliteState> state(const SatelliteId& sat, geo::GpsTime t,
                                      OrbitSource* source = nullptr) const;
  // Why select() finds nothing, e.g. "all 12 records unhealthy".
  std::string unavailable_reason(const SatelliteId& sat, geo::GpsTime t) const;

  std::vector<SatelliteId> satellites() const;
  // The satellites with at least one healthy record kept by the screening (broadcast or
  // almanac), with the radius of their orbit at that record's epoch [m].
  std::map<SatelliteId, double> orbit_radii() const;
  const std::vector<ScreenedRecord>& screened() const { return screened_; }
  // The GPS broadcast ionosphere coefficients of the files' headers (the last file's win).
  void set_gps_klobuchar(const KlobucharCoefficients& k) { gps_klobuchar_ = k; }
  const std::optional<KlobucharCoefficients>& gps_klobuchar() const { return gps_klobuchar_; }
  // What the readers read and did not use (e.g. a RINEX 4 file's CNAV and STO records), one
  // line per file, for the commands to report.
  void add_note(std::string note) { notes_.push_back(std::move(note)); }
  const std::vector<std::string>& notes() const { return notes_; }
  std::size_t ephemeris_count() const;
  std::size_t almanac_count() const;

 private:
  struct Entry {
    Ephemeris record;
    std::string file;
  };
  // The healthy entry nearest to t among those at most `window` from it (binary search for the
  // window's start in `entries`, sorted by reference epoch); with `within_validity`, only one
  // whose own validity covers t (the window then bounds every entry's validity).
  static const Entry* nearest_healthy(const std::vector<Entry>& entries, double window,
                                      geo::GpsTime t, bool within_validity);
  double extrapolation_limit(const SatelliteId& sat) const;
  void screen(std::vector<Entry>& entries);
  // SP3 samples against the broadcast orbit at the sample's time (where a healthy record is
  // valid): a sample more than kConsistencyThreshold away is dropped and reported, so one
  // corrupted sample cannot be preferred over a consistent broadcast record (its gap then falls
  // back to broadcast through the interpolation's gap rule).
  void screen_sp3();

  std::map<SatelliteId, std::vector<Entry>> ephemerides_;
  std::map<SatelliteId, std::vector<Entry>> almanacs_;
  std::map<SatelliteId, std::vector<Sp3Track>> sp3_;
  std::map<SatelliteId, double> max_validity_ephemeris_, max_validity_almanac_;
  std::vector<ScreenedRecord> screened_;
  std::optional<KlobucharCoefficients> gps_klobuchar_;
  std::vector<std::string> notes_;
  std::map<SatelliteId, int> screened_count_;
  double extrapolate_s_ = 0;
  bool finalized_ = false;
};

}  // namespace canyon::gnss
