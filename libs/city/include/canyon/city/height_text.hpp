#pragma once
// Parsing of building height attributes as found in OSM, CityGML and cadastral data.

#include <optional>
#include <string_view>

namespace canyon::city {

// "17.5", "17.5 m", "17.5m", "17,5", "57 ft", "57'" -> metres. Sentinels (-9999, 9999, 0),
// negative, implausible (> kMaxPlausibleHeightM) or non-numeric values -> nullopt (missing).
inline constexpr double kMaxPlausibleHeightM = 2000.0;
std::optional<double> parse_height_text(std::string_view text);

}  // namespace canyon::city
