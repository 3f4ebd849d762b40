#pragma once
// The colour classes of the store's variables, shared by the QGIS styles (.qml beside every
// mosaic) and the HTML report's map images, so both show the same colours for the same values.

#include <string>
#include <vector>

namespace canyon::gis {

struct StyleClass {
  double upper;        // upper bound of the class (value <= upper); +inf for the last class
  const char* colour;  // #rrggbb
  const char* label;
};

// Classes of a continuous variable (error_max_m, error_mean_m, cp, n_sats_used, hdop); empty
// for another name.
const std::vector<StyleClass>& style_classes(const std::string& variable);

// The class colour of `value` (the last class's above every bound).
const char* class_colour(const std::vector<StyleClass>& classes, double value);

// Mask colours (bit flags: 1 obstacle, 2 no fix at any epoch, 4 no fix at some epochs).
inline constexpr const char* kObstacleColour = "#7f7f7f";
inline constexpr const char* kNoFixColour = "#000000";
inline constexpr const char* kPartialFixColour = "#ff7f00";

}  // namespace canyon::gis
