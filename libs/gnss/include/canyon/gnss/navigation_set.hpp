#pragma once
// All navigation data loaded for a job: broadcast ephemerides and almanacs from any number of
// files, screened and indexed per satellite. Immutable after finalize(): every const member is
// thread-safe.
//
// Selection rule for a satellite at time t: the broadcast record nearest in time (by toe, tb or
// t0) among healthy, consistent records whose validity covers t; failing that, the nearest
// healthy almanac within its validity; failing that, none (with a reason).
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
#include "canyon/gnss/ephemeris.hpp"
#include "canyon/gnss/orbit.hpp"

namespace canyon::gnss {

enum class OrbitSource { Broadcast, Almanac };  // printed as "ephemeris" / "almanac"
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

  void add(std::vector<Ephemeris> records, const std::string& file);
  void add(const std::vector<Almanac>& almanacs, const std::string& file);
  // Sorts, removes duplicates (same satellite and epoch, same orbit within 1 m) and screens.
  void finalize();

  struct Selection {
    const Ephemeris* record;
    OrbitSource source;
  };
  std::optional<Selection> select(const SatelliteId& sat, geo::GpsTime t) const;
  std::optional<SatelliteState> state(const SatelliteId& sat, geo::GpsTime t,
                                      OrbitSource* source = nullptr) const;
  // Why select() finds nothing, e.g. "all 12 records unhealthy".
  std::string unavailable_reason(const SatelliteId& sat, geo::GpsTime t) const;

  std::vector<SatelliteId> satellites() const;
  const std::vector<ScreenedRecord>& screened() const { return screened_; }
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
  // `entries` sorted by reference epoch; `max_validity` bounds every entry's validity, so only
  // the records within that window of t are examined (binary search for its start).
  static const Entry* nearest_valid(const std::vector<Entry>& entries, double max_validity,
                                    geo::GpsTime t);
  void screen(std::vector<Entry>& entries);

  std::map<SatelliteId, std::vector<Entry>> ephemerides_;
  std::map<SatelliteId, std::vector<Entry>> almanacs_;
  std::map<SatelliteId, double> max_validity_ephemeris_, max_validity_almanac_;
  std::vector<ScreenedRecord> screened_;
  std::vector<std::string> notes_;
  std::map<SatelliteId, int> screened_count_;
  bool finalized_ = false;
};

}  // namespace canyon::gnss
