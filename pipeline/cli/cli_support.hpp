#pragma once
// Shared pieces of the subcommands: option parsing helpers and the error-reporting convention
// (messages "canyon <cmd>: error: FILE:LINE: problem" on stderr, exit 1 for bad input).

#include <optional>
#include <string>

#include "canyon/geo/ellipsoid.hpp"

namespace canyon::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitBadInput = 1;
inline constexpr int kExitUsage = 2;

// "LAT,LON[,H]" in degrees and metres above the WGS 84 ellipsoid. Throws std::invalid_argument.
geo::Geodetic parse_lat_lon_height(const std::string& text);

}  // namespace canyon::cli
