#pragma once
// Mission files for ground-control software, one per chosen route (request x planner), in
// OUT/missions/: a QGroundControl plan (`.plan`, JSON, "Plan" version 1 with a version-2
// mission), a MAVLink waypoint file (`.waypoints`, "QGC WPL 110", read by QGroundControl,
// Mission Planner and MAVProxy) and a KML for Google Earth. Each mission is take-off at the
// start, the route's waypoints (mission_path), landing at the destination.
//
// Altitudes: `relative` (the default) is MAV_FRAME_GLOBAL_RELATIVE_ALT, metres above the home
// position (the start's ground), for each waypoint its layer's surface there (ground + flight
// height, or a fixed altitude) less the home's ground; `amsl` is MAV_FRAME_GLOBAL, orthometric
// heights (through the geoid where the store's ground is ellipsoidal). The KML is always
// `absolute` (Google Earth's: above mean sea level) when the store records its ground's vertical
// reference, else `relativeToGround`.

#include <optional>
#include <string>

#include "canyon/geo/crs.hpp"
#include "mission_waypoints.hpp"

namespace canyon::planner {

struct MissionOptions {
  bool qgc = false, wpl = false, kml = false;
  bool amsl = false;  // altitudes above mean sea level instead of above home
  bool any() const { return qgc || wpl || kml; }
};

// Parses "qgc,wpl,kml" (any subset, any order). Throws std::invalid_argument naming the bad
// word.
void parse_mission_formats(const std::string& list, MissionOptions& options);

// A file name from a request id and a planner: the id's letters, digits, '-', '_' and '.'
// kept, anything else '_' and then '~' and a short hash of the id appended, so that two ids
// never share a file (an id cannot contain the '~' of another's changed name; duplicate ids
// are refused by the manifest reader).
std::string mission_file_stem(const std::string& id, const std::string& planner);

// Writes the files `options` asks for into `dir`. `undulation_m`: the geoid's N at the start,
// when the store records its ground's reference (nullopt: no AMSL known). Throws
// std::runtime_error naming the file when it cannot be written, std::invalid_argument when AMSL
// is asked for and unknown.
void write_mission_files(const std::string& dir, const MissionOptions& options,
                         const std::string& id, const std::string& planner,
                         const SlotLayers& layers, const MissionPath& path,
                         const geo::CoordinateTransform& to_wgs, const Endpoints& ends,
                         plan::Cell start, plan::Cell dest, std::optional<double> undulation_m);

}  // namespace canyon::planner
