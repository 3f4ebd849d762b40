#pragma once
// The store folder's layout, relative to the store directory; nothing outside libs/store builds
// these names.
//
//   index.gpkg                                          the index (GeoPackage)
//   fragments/shard-K-of-N.gpkg                         a shard's index, until merged
//   rasters/<slot>/<height>/tXXXX_YYYY_<fp12>.tif       a unit's Float32 values (COG)
//   rasters/<slot>/<height>/tXXXX_YYYY_<fp12>_mask.tif  its bit mask (COG)
//   mosaics/<slot>/v<version12>/<height>/<variable>.vrt a published version (immutable)
//   mosaics/<slot>/<height>/<variable>.vrt (+ .qml)     the same, rewritten in place, for people
//   canyon.qgs                                          the QGIS project
//
// Unit files carry the unit's fingerprint, so a recomputed unit never overwrites a file a
// published mosaic still points at.

#include <string>

#include "store_index.hpp"

namespace canyon::store::paths {

inline constexpr const char* kIndex = "index.gpkg";
inline constexpr const char* kProject = "canyon.qgs";
inline constexpr const char* kFragments = "fragments";
inline constexpr const char* kRasters = "rasters";
inline constexpr const char* kMosaics = "mosaics";
inline constexpr const char* kLock = ".canyon-lock";  // the writer lock (never deleted)

// A path read from the index, checked before anything opens or deletes it: relative, no "." or
// ".." component, no empty component. Throws std::runtime_error naming it otherwise.
const std::string& checked(const std::string& relative);

std::string fragment(int index, int count);
std::string fragment_lock(int index, int count);
std::string unit_values(const UnitKey& key, const std::string& height_label,
                        const std::string& fingerprint);
std::string unit_mask(const UnitKey& key, const std::string& height_label,
                      const std::string& fingerprint);
std::string version_dir(const std::string& version);  // "v" + first 12 hex digits
bool is_version_dir(const std::string& name);
std::string versioned_mosaic(const std::string& slot, const std::string& version,
                             const std::string& height_label, const std::string& variable);
std::string stable_mosaic(const std::string& slot, const std::string& height_label,
                          const std::string& variable);
// mosaics/<slot>/v<version>/<height>/<variable>.vrt -> mosaics/<slot>/<height>/<variable>.vrt
std::string stable_of(const std::string& versioned);

}  // namespace canyon::store::paths
