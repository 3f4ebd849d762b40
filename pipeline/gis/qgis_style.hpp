#pragma once
// QGIS layer styles (.qml) for the store's mosaics. QGIS loads `<name>.qml` next to `<name>.vrt`
// as the layer's default style, so an analyst who opens a mosaic sees the error classes at once.

#include <string>

namespace canyon::gis {

// The QGIS version the styles and the project are written for: the oldest the tests open them
// with (Debian 12's 3.22). An older QGIS warns of a "newer version"; newer ones open it quietly.
inline constexpr const char* kQgisVersion = "3.22.0";

// QML text for a store variable (error_max_m, error_mean_m, cp, n_sats_used, hdop, mask);
// empty for an unknown variable.
std::string qgis_style(const std::string& variable);

// The <pipe> element of that style (renderer and its settings), as a QGIS project embeds it in
// each raster layer; empty for an unknown variable.
std::string qgis_pipe(const std::string& variable);

}  // namespace canyon::gis
