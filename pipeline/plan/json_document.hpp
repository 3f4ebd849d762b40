#pragma once
// Reading a whole JSON file (GeoJSON manifests and point lists, routes.geojson) with the error
// every reader gives: InputError "FILE: cannot open[ WHAT]" or "FILE: not JSON: ...".

#include <nlohmann/json.hpp>
#include <string>

namespace canyon::planner {

// `what`, when given, ends the "cannot open" message (e.g. "the manifest").
nlohmann::json read_json_document(const std::string& path, const std::string& what = "");

}  // namespace canyon::planner
