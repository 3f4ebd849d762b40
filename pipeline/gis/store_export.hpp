#pragma once
// `canyon store export`: the store's published mosaics as one Cloud-Optimised GeoTIFF each
// (what web viewers and /vsicurl/ readers want, rather than a VRT over many tiles) and a STAC
// catalogue over them (STAC 1.0.0: one Catalog, one Item per published slot with an asset per
// (height, variable), datetime range, the projection and raster extensions v1.1.0), the
// convention GIS catalogues and tile servers read.
//
// Layout under OUT: catalog.json; <slot>/<slot>.json (the Item); <slot>/<height>/<variable>.tif.
// Every file is written under a temporary name and renamed into place, so an interrupted export
// leaves whole files; a COG already there with the same source mosaic version is kept (re-runs
// only add what is new).

#include <functional>
#include <optional>
#include <string>

#include "canyon/store/slot_choice.hpp"

namespace canyon::gis {

struct ExportResult {
  int items = 0, cogs_written = 0, cogs_kept = 0;
  int slots_removed = 0;  // folders of slots the store no longer publishes
};

// `slot`: only that published slot (TileStore::slot_at's rule), else every one. Throws
// std::runtime_error naming the file on a GDAL or write failure, or naming the published slots
// when `slot` is none of them (before anything is written).
ExportResult export_store(const std::string& store_dir, const std::string& out_dir,
                          const std::optional<store::SlotChoice>& slot,
                          const std::function<void(const std::string&)>& progress = {});

}  // namespace canyon::gis
