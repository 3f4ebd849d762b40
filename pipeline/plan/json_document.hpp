#pragma once
// Reading a whole JSON file (GeoJSON manifests and point lists, routes.geojson, validation
// summaries) with the error every reader gives: InputError "FILE: cannot open[ WHAT]" or
// "FILE: not JSON: ...". Nesting is bounded (kMaxJsonDepth): a hostile file nested 100,000
// levels deep would otherwise exhaust the stack in the recursive copies and destructors of the
// parsed tree.

#include <istream>
#include <nlohmann/json.hpp>
#include <string>

#include "canyon/core/error.hpp"

namespace canyon::planner {

// GeoJSON needs about 8 levels (a MultiPolygon's coordinates in a Feature of a collection).
inline constexpr int kMaxJsonDepth = 128;

// Parses `in` (named `path` in errors) into a Json (nlohmann::json or ordered_json); throws
// InputError for text that is not JSON, a number out of range, or nesting deeper than
// kMaxJsonDepth.
template <class Json>
Json parse_json_bounded(std::istream& in, const std::string& path) {
  const auto bound = [&](int depth, typename Json::parse_event_t event, Json&) {
    if (depth > kMaxJsonDepth &&
        (event == Json::parse_event_t::object_start || event == Json::parse_event_t::array_start))
      throw InputError(
          path, 0,
          "not JSON canyon reads: nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    return true;
  };
  try {
    return Json::parse(in, bound);
  } catch (const nlohmann::json::exception& e) {
    // parse_error, and out_of_range for a number too large for a double (found by fuzzing:
    // "6666666666666666e66666666666" escaped every reader as an unhandled exception).
    throw InputError(path, 0, std::string("not JSON: ") + e.what());
  }
}

// `what`, when given, ends the "cannot open" message (e.g. "the manifest").
nlohmann::json read_json_document(const std::string& path, const std::string& what = "");

}  // namespace canyon::planner
