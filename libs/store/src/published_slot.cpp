#include "canyon/store/published_slot.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace canyon::store {

bool PublishedLayer::has(const std::string& variable) const {
  return mosaics_.count(variable) != 0;
}

const std::string& PublishedLayer::relative_path(const std::string& variable) const {
  const auto it = mosaics_.find(variable);
  if (it == mosaics_.end())
    throw std::runtime_error(store_dir_ + ": slot " + slot_id_ + " has no " + variable +
                             " mosaic for " + height_.label);
  return it->second;
}

std::string PublishedLayer::path(const std::string& variable) const {
  return (std::filesystem::path(store_dir_) / relative_path(variable)).string();
}

std::vector<std::string> PublishedLayer::variables() const {
  std::vector<std::string> out;
  for (const auto& [name, path] : mosaics_) out.push_back(name);
  return out;
}

PublishedSlot::PublishedSlot(std::string store_dir, SlotState state,
                             const std::vector<HeightDef>& heights,
                             const std::vector<MosaicRow>& mosaics)
    : store_dir_(std::move(store_dir)), state_(std::move(state)) {
  if (!state_.published_version)
    throw std::logic_error("slot " + state_.slot.id + " is not published");
  for (const HeightDef& h : heights) {
    PublishedLayer layer;
    layer.height_ = h;
    layer.store_dir_ = store_dir_;
    layer.slot_id_ = state_.slot.id;
    for (const MosaicRow& m : mosaics)
      if (m.height == h.idx) layer.mosaics_[m.variable] = m.path;
    layers_.push_back(std::move(layer));
  }
}

const PublishedLayer& PublishedSlot::layer(double height_m) const {
  std::string have;
  for (const PublishedLayer& l : layers_) {
    if (std::abs(l.height().height_m - height_m) < 1e-6) return l;
    char text[32];
    std::snprintf(text, sizeof text, "%s%g", have.empty() ? "" : ", ", l.height().height_m);
    have += text;
  }
  char want[32];
  std::snprintf(want, sizeof want, "%g", height_m);
  throw std::runtime_error(store_dir_ + ": no height layer " + want +
                           " m (layers: " + (have.empty() ? "none" : have + " m") + ")");
}

const PublishedLayer& PublishedSlot::layer_at_index(int height_idx) const {
  for (const PublishedLayer& l : layers_)
    if (l.height().idx == height_idx) return l;
  throw std::runtime_error(store_dir_ + ": no height layer with index " +
                           std::to_string(height_idx));
}

}  // namespace canyon::store
