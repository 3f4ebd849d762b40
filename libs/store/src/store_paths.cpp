#include "store_paths.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <vector>

namespace canyon::store::paths {
namespace fs = std::filesystem;

const std::string& checked(const std::string& relative) {
  const fs::path p(relative);
  bool ok = !relative.empty() && p.is_relative() && relative.find('\0') == std::string::npos;
  for (const auto& c : p) ok = ok && !c.empty() && c != "." && c != "..";
  if (!ok) {
    throw std::runtime_error("the index holds an unsafe path '" + relative +
                             "' (not a plain path inside the store): refusing to use it");
  }
  return relative;
}

std::string fragment_lock(int index, int count) {
  return std::string(kFragments) + "/.canyon-lock.shard-" + std::to_string(index) + "-of-" +
         std::to_string(count);
}

std::string fragment(int index, int count) {
  return std::string(kFragments) + "/shard-" + std::to_string(index) + "-of-" +
         std::to_string(count) + ".gpkg";
}

namespace {
std::string unit_stem(const UnitKey& k, const std::string& label, const std::string& fp) {
  char tile[48];
  std::snprintf(tile, sizeof tile, "t%04d_%04d", k.tx, k.ty);
  return std::string(kRasters) + "/" + k.slot + "/" + label + "/" + tile + "_" + fp.substr(0, 12);
}
}  // namespace

std::string unit_values(const UnitKey& k, const std::string& label, const std::string& fp) {
  return unit_stem(k, label, fp) + ".tif";
}

std::string unit_mask(const UnitKey& k, const std::string& label, const std::string& fp) {
  return unit_stem(k, label, fp) + "_mask.tif";
}

std::string version_dir(const std::string& version) {
  return "v" + version.substr(0, 12);
}

bool is_version_dir(const std::string& name) {
  return name.size() == 13 && name[0] == 'v' &&
         name.find_first_not_of("0123456789abcdef", 1) == std::string::npos;
}

std::string versioned_mosaic(const std::string& slot, const std::string& version,
                             const std::string& label, const std::string& variable) {
  return std::string(kMosaics) + "/" + slot + "/" + version_dir(version) + "/" + label + "/" +
         variable + ".vrt";
}

std::string stable_mosaic(const std::string& slot, const std::string& label,
                          const std::string& variable) {
  return std::string(kMosaics) + "/" + slot + "/" + label + "/" + variable + ".vrt";
}

std::string stable_of(const std::string& path) {
  const fs::path p(path);
  std::vector<std::string> parts;
  for (const auto& c : p) parts.push_back(c.string());
  if (parts.size() == 5 && parts[0] == kMosaics && is_version_dir(parts[2]))
    return (fs::path(parts[0]) / parts[1] / parts[3] / parts[4]).string();
  return path;
}

}  // namespace canyon::store::paths
