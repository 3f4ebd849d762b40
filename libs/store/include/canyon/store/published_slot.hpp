#pragma once
// The read side of a published slot: one version of it (the store's readers never see a mix),
// its height layers and, per layer, its bands (the VRT mosaics of that version). A value: it
// keeps the paths, not the store, so it may outlive the TileStore it came from.

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "canyon/store/raster_io.hpp"
#include "canyon/store/store_types.hpp"

namespace canyon::store {

// One height layer of a published slot.
class PublishedLayer {
 public:
  const HeightDef& height() const { return height_; }
  // Whether this version has a mosaic of `variable` (older stores lack later variables).
  bool has(const std::string& variable) const;
  // The mosaic's absolute path; throws std::runtime_error naming the store, slot, layer and
  // variable when there is none.
  std::string path(const std::string& variable) const;
  // The same, relative to the store folder (as the index records it).
  const std::string& relative_path(const std::string& variable) const;
  // A point sampler of the variable's mosaic (see path() for the error).
  RasterSampler band(const std::string& variable) const { return RasterSampler(path(variable)); }
  // The variables this layer has, in name (byte) order.
  std::vector<std::string> variables() const;

 private:
  friend class PublishedSlot;
  HeightDef height_;
  std::string store_dir_, slot_id_;
  std::map<std::string, std::string> mosaics_;  // variable -> path relative to the store
};

class PublishedSlot {
 public:
  // `mosaics` relative to `store_dir`; `heights` the store's layers.
  PublishedSlot(std::string store_dir, SlotState state, const std::vector<HeightDef>& heights,
                const std::vector<MosaicRow>& mosaics);

  const SlotDef& def() const { return state_.slot; }
  const std::string& id() const { return state_.slot.id; }
  // The published content's digest: equal versions are equal rasters.
  const std::string& version() const { return *state_.published_version; }
  const SlotState& state() const { return state_; }

  const std::vector<PublishedLayer>& layers() const { return layers_; }
  // The layer at `height_m` (within 1e-6 m); throws std::runtime_error listing the store's
  // layers when there is none.
  const PublishedLayer& layer(double height_m) const;
  const PublishedLayer& layer_at_index(int height_idx) const;

 private:
  std::string store_dir_;
  SlotState state_;
  std::vector<PublishedLayer> layers_;
};

}  // namespace canyon::store
