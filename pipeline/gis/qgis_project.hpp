#pragma once
// The store's QGIS decorations (store::StoreDecorations): a .qml style beside every stable
// mosaic, and one project (`canyon.qgs`) with the buildings of the latest run, the tile grid
// (the index's `tiles` layer) and, grouped by slot and height, every published mosaic styled as
// its .qml. Paths are relative to the project, so the store can be moved. The store rewrites the
// project whenever the set of published slots changes.

#include <memory>
#include <string>

#include "canyon/store/tile_store.hpp"

namespace canyon::gis {

class QgisDecorations final : public store::StoreDecorations {
 public:
  std::string mosaic_style(const std::string& variable) const override;
  std::string project(const store::TileStore& store) const override;
};

// The decorations every writer of a store sets (map, merge, prune).
std::shared_ptr<const store::StoreDecorations> qgis_decorations();

}  // namespace canyon::gis
