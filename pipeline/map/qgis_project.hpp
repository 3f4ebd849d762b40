#pragma once
// One QGIS project per store (`<store>/canyon.qgs`): the buildings of the latest run, the tile
// grid (the index's `tiles` layer) and, grouped by slot and height, every published mosaic with
// the same style as its .qml. Paths are relative to the project, so the store can be moved.
// Rewritten (atomically) whenever the set of published slots changes.

#include <string>

namespace canyon::map {

// Writes `<store>/canyon.qgs` from the store's index; returns its path. Throws
// std::runtime_error naming the file when it cannot be written.
std::string write_qgis_project(const std::string& store_dir);

std::string qgis_project_path(const std::string& store_dir);

}  // namespace canyon::map
