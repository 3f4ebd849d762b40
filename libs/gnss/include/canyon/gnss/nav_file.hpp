#pragma once
// Loading navigation inputs of any supported format, detected from the content (never the name).

#include <string>
#include <vector>

#include "canyon/gnss/navigation_set.hpp"

namespace canyon::gnss {

enum class NavFormat { RinexNav, Yuma, Sem, Sp3, Unknown };
std::string_view to_string(NavFormat format);

// Reads the (decompressed) start of the file. Throws InputError if it cannot be read.
NavFormat detect_nav_format(const std::string& path);

// Adds a RINEX nav, YUMA, SEM or SP3 file to `nav`. Almanac weeks (10-bit) are resolved against
// `reference`. Throws InputError for an unknown format or bad content. Call nav.finalize() after
// the last file.
void load_nav_file(NavigationSet& nav, const std::string& path, geo::GpsTime reference);

// What every stage does with its navigation inputs, in one call: a set propagating broadcast
// records up to `extrapolate_h` hours past their validity (0: off), every file of `files` loaded
// (in order; almanac weeks resolved against `reference`), finalized. Throws as load_nav_file.
NavigationSet load_navigation(const std::vector<std::string>& files, geo::GpsTime reference,
                              double extrapolate_h);

}  // namespace canyon::gnss
