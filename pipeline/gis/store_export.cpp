#include "store_export.hpp"

#include <gdal_priv.h>
#include <gdal_utils.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <vector>

#include "canyon/core/digest.hpp"
#include "canyon/geo/crs.hpp"
#include "canyon/store/durable_file.hpp"
#include "canyon/store/file_lock.hpp"
#include "canyon/store/output_folder.hpp"
#include "canyon/store/tile_store.hpp"
#include "qgis_style.hpp"

namespace canyon::gis {
namespace {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr const char* kStacVersion = "1.0.0";
constexpr const char* kProjectionExt =
    "https://stac-extensions.github.io/projection/v1.1.0/schema.json";
constexpr const char* kRasterExt = "https://stac-extensions.github.io/raster/v1.1.0/schema.json";
constexpr const char* kCogType = "image/tiff; application=geotiff; profile=cloud-optimized";
// Metadata item naming the store mosaic a COG was made from (a versioned, immutable VRT).
constexpr const char* kSourceKey = "CANYON_SOURCE_MOSAIC";
// Metadata item with the digest of the index's checksums of the mosaic's unit rasters: the
// content the COG was made from, not only its name.
constexpr const char* kDigestKey = "CANYON_SOURCE_DIGEST";

struct GdalDeleter {
  void operator()(GDALDatasetH d) const { GDALClose(d); }
};
using Dataset = std::unique_ptr<void, GdalDeleter>;

// STAC raster extension's data_type from GDAL's.
std::string stac_data_type(GDALDataType t) {
  switch (t) {
    case GDT_Byte:
      return "uint8";
    case GDT_UInt16:
      return "uint16";
    case GDT_Int16:
      return "int16";
    case GDT_UInt32:
      return "uint32";
    case GDT_Int32:
      return "int32";
    case GDT_Float32:
      return "float32";
    case GDT_Float64:
      return "float64";
    default:
      return "other";
  }
}

// The unit rasters of one mosaic (height, variable) of a slot, in tile order.
std::vector<store::RasterRow> mosaic_rasters(const std::vector<store::UnitRow>& units, int height,
                                             const std::string& variable) {
  std::vector<std::pair<std::pair<int, int>, store::RasterRow>> found;
  for (const auto& u : units) {
    if (u.key.height != height) continue;
    for (const auto& r : u.rasters)
      if (r.variable == variable) found.push_back({{u.key.tx, u.key.ty}, r});
  }
  std::sort(found.begin(), found.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<store::RasterRow> out;
  for (auto& [_, r] : found) out.push_back(std::move(r));
  return out;
}

std::string source_digest(const std::vector<store::RasterRow>& rasters) {
  // "cog-2": COGs with a band unit (older exports are written again once).
  std::string text = "cog-2\n";
  for (const auto& r : rasters) text += r.path + " " + r.sha256 + "\n";
  return sha256_hex(text);
}

// True when `cog` exists, was made from `source` with the content `digest`, and is the file the
// previous export recorded (its SHA-256 in the item, `recorded_sha256`): a COG damaged after
// it was written, or made from a store raster that has since been repaired, is written again.
bool up_to_date(const std::string& cog, const std::string& source, const std::string& digest,
                const std::string& recorded_sha256) {
  if (recorded_sha256.empty() || !fs::exists(cog)) return false;
  {
    Dataset d(GDALOpen(cog.c_str(), GA_ReadOnly));
    if (!d) return false;
    const char* v = GDALGetMetadataItem(d.get(), kSourceKey, nullptr);
    const char* g = GDALGetMetadataItem(d.get(), kDigestKey, nullptr);
    if (!v || source != v || !g || digest != g) return false;
  }
  return sha256_file(cog) == recorded_sha256;
}

// Before a COG is made from them: the store rasters are what the index says (a tampered or
// damaged tile is refused, not exported).
void verify_sources(const store::TileStore& store, const std::vector<store::RasterRow>& rasters) {
  for (const auto& r : rasters) {
    const std::string path = store.absolute(r.path);
    if (sha256_file(path) != r.sha256)
      throw std::runtime_error(path +
                               ": does not match its checksum in the store's index (damaged or "
                               "changed since it was written): run 'canyon store verify', then "
                               "'canyon map' to recompute it; nothing exported from it");
  }
}

void write_cog(const std::string& source_vrt, const std::string& source_key,
               const std::string& digest, const std::string& unit, const std::string& cog) {
  Dataset mosaic(GDALOpen(source_vrt.c_str(), GA_ReadOnly));
  if (!mosaic)
    throw std::runtime_error(source_vrt + ": cannot open (" + CPLGetLastErrorMsg() + ")");
  // Through an in-memory VRT of the mosaic carrying the band's unit (GDAL's translate has no
  // option for it, and a COG must not be updated after it is written): QGIS and gdalinfo show
  // "m" for the errors.
  const char* vrt_argv[] = {"-of", "VRT", nullptr};
  std::unique_ptr<GDALTranslateOptions, decltype(&GDALTranslateOptionsFree)> vrt_options(
      GDALTranslateOptionsNew(const_cast<char**>(vrt_argv), nullptr), GDALTranslateOptionsFree);
  int vrt_error = 0;
  Dataset src(GDALTranslate("", mosaic.get(), vrt_options.get(), &vrt_error));
  if (!src || vrt_error)
    throw std::runtime_error(source_vrt + ": cannot read (" + CPLGetLastErrorMsg() + ")");
  if (!unit.empty()) GDALSetRasterUnitType(GDALGetRasterBand(src.get(), 1), unit.c_str());
  const std::string mo = std::string(kSourceKey) + "=" + source_key;
  const std::string mo_digest = std::string(kDigestKey) + "=" + digest;
  // Nearest-neighbour overviews: every overview value is a value of the map (an averaged error
  // or CP would be one no cell has).
  const char* argv[] = {
      "-of", "COG",           "-co", "COMPRESS=DEFLATE",   "-co",  "PREDICTOR=YES",
      "-co", "BLOCKSIZE=256", "-co", "RESAMPLING=NEAREST", "-co",  "OVERVIEWS=AUTO",
      "-mo", mo.c_str(),      "-mo", mo_digest.c_str(),    nullptr};
  std::unique_ptr<GDALTranslateOptions, decltype(&GDALTranslateOptionsFree)> options(
      GDALTranslateOptionsNew(const_cast<char**>(argv), nullptr), GDALTranslateOptionsFree);
  const std::string part = store::part_path(cog);
  int usage_error = 0;
  Dataset out(GDALTranslate(part.c_str(), src.get(), options.get(), &usage_error));
  if (!out || usage_error) {
    std::error_code ec;
    fs::remove(part, ec);
    throw std::runtime_error(cog + ": GDAL could not write the COG (" + CPLGetLastErrorMsg() + ")");
  }
  out.reset();  // closed: the file is complete
  store::commit_part(cog);
}

Json asset_of(const std::string& cog_abs, const std::string& href, const std::string& title,
              const store::VariableDef* var, double resolution_m) {
  Dataset d(GDALOpen(cog_abs.c_str(), GA_ReadOnly));
  if (!d) throw std::runtime_error(cog_abs + ": cannot open the COG just written");
  GDALRasterBandH b = GDALGetRasterBand(d.get(), 1);
  int has_nodata = 0;
  const double nodata = GDALGetRasterNoDataValue(b, &has_nodata);
  Json band = {{"data_type", stac_data_type(GDALGetRasterDataType(b))},
               {"spatial_resolution", resolution_m}};
  if (has_nodata) band["nodata"] = nodata;
  if (var && !var->unit.empty()) band["unit"] = var->unit;
  Json a = {{"href", href}, {"type", kCogType}, {"title", title}, {"roles", {"data"}}};
  if (var && !var->description.empty()) a["description"] = var->description;
  a["raster:bands"] = Json::array({band});
  return a;
}

// The grid's footprint in WGS 84 (its corners: a UTM grid of a city is a near-rectangle there)
// and, in the grid's CRS, its bounds.
struct Footprint {
  Json ring = Json::array();
  double lon_min = 180, lon_max = -180, lat_min = 90, lat_max = -90;
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

Footprint footprint_of(const store::GridDefinition& g) {
  Footprint f;
  const geo::CoordinateTransform to_wgs(geo::Crs::from_user_input(g.crs_wkt), geo::Crs::wgs84());
  f.x0 = g.origin_x, f.y0 = g.origin_y;
  f.x1 = f.x0 + g.resolution_m * static_cast<double>(g.cells_x);
  f.y1 = f.y0 + g.resolution_m * static_cast<double>(g.cells_y);
  std::vector<geo::XY> ring = {{f.x0, f.y0}, {f.x1, f.y0}, {f.x1, f.y1}, {f.x0, f.y1}};
  to_wgs.apply(ring);
  for (const auto& p : ring) {
    f.lon_min = std::min(f.lon_min, p.x), f.lon_max = std::max(f.lon_max, p.x);
    f.lat_min = std::min(f.lat_min, p.y), f.lat_max = std::max(f.lat_max, p.y);
    f.ring.push_back({p.x, p.y});
  }
  f.ring.push_back(f.ring.front());
  return f;
}

// The item an earlier export wrote for the slot (each asset's recorded SHA-256), or {}.
Json previous_item(const fs::path& item_path) {
  if (!fs::exists(item_path)) return Json::object();
  std::ifstream in(item_path);
  Json previous = Json::parse(in, nullptr, false);
  return previous.is_object() ? previous : Json::object();
}

// Writes `text` to `path` unless the file already holds it.
void write_if_changed(const std::string& path, const std::string& text) {
  std::ifstream in(path, std::ios::binary);
  const std::string there((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (there != text) store::write_file_durably(path, text);
}

// One COG per (height, variable) of the slot, with the store's QGIS style beside it (QGIS opens
// NAME.tif with NAME.qml); COGs whose content is current are kept. Returns the item's assets.
Json export_assets(const store::TileStore& store, const store::PublishedSlot& slot,
                   const fs::path& slot_dir, const Json& previous,
                   const std::map<std::string, store::VariableDef>& vars, double resolution_m,
                   const std::function<void(const std::string&)>& progress, ExportResult& result) {
  const std::vector<store::UnitRow> units = store.expected_unit_rows(slot.id());
  Json assets = Json::object();
  for (const store::PublishedLayer& layer : slot.layers()) {
    for (const std::string& variable : layer.variables()) {
      const store::HeightDef& h = layer.height();
      const std::string& mosaic = layer.relative_path(variable);
      const std::string rel = h.label + "/" + variable + ".tif";
      const std::string cog = (slot_dir / rel).string();
      const std::string key = h.label + "_" + variable;
      fs::create_directories(fs::path(cog).parent_path());
      const std::vector<store::RasterRow> sources = mosaic_rasters(units, h.idx, variable);
      const std::string digest = source_digest(sources);
      std::string recorded;
      if (previous.contains("assets") && previous["assets"].is_object() &&
          previous["assets"].contains(key) && previous["assets"][key].is_object())
        recorded = previous["assets"][key].value("canyon:sha256", std::string());
      const auto v = vars.find(variable);
      const store::VariableDef* var = v == vars.end() ? nullptr : &v->second;
      // Current: its SHA-256 is the recorded one (up_to_date hashed the file).
      const bool current = up_to_date(cog, mosaic, digest, recorded);
      if (current) {
        ++result.cogs_kept;
      } else {
        if (progress) progress(slot.id() + "/" + rel);
        verify_sources(store, sources);
        write_cog(layer.path(variable), mosaic, digest, var ? var->unit : std::string(), cog);
        ++result.cogs_written;
      }
      if (const std::string qml = qgis_style(variable); !qml.empty())
        write_if_changed(fs::path(cog).replace_extension(".qml").string(), qml);
      Json asset = asset_of(cog, "./" + rel, variable + " " + h.label, var, resolution_m);
      asset["canyon:sha256"] = current ? recorded : sha256_file(cog);
      // Which layer: its height and what the height is above (ground, geoid or ellipsoid).
      asset["canyon:height_m"] = h.height_m;
      asset["canyon:height_reference"] = h.reference.value_or("ground");
      assets[key] = std::move(asset);
    }
  }
  return assets;
}

// The slot's STAC item (projection extension: the grid; canyon: its version and orbits).
Json stac_item(const store::TileStore& store, const store::PublishedSlot& slot,
               const store::GridDefinition& g, const Footprint& f, Json assets) {
  const store::SlotState& st = slot.state();
  Json props = {{"datetime", nullptr},
                {"start_datetime", st.slot.start_utc},
                {"end_datetime", st.slot.end_utc},
                {"proj:shape", {g.cells_y, g.cells_x}},
                {"proj:transform", {g.resolution_m, 0.0, f.x0, 0.0, -g.resolution_m, f.y1}},
                {"proj:bbox", {f.x0, f.y0, f.x1, f.y1}}};
  if (g.srs_id > 0) {
    props["proj:epsg"] = g.srs_id;
  } else {
    props["proj:epsg"] = nullptr;
    props["proj:wkt2"] = g.crs_wkt;
  }
  props["canyon:published_version"] = *st.published_version;
  // The orbits the slot was mapped from (broadcast, extrapolated, SP3; their ages).
  try {
    const auto orbits = store.slot_orbits(st.slot.id);
    if (!orbits.empty()) props["canyon:orbits"] = store::summarize_orbits(orbits);
  } catch (const std::exception&) {  // a store from before the orbit table
  }
  return {{"type", "Feature"},
          {"stac_version", kStacVersion},
          {"stac_extensions", {kProjectionExt, kRasterExt}},
          {"id", st.slot.id},
          {"geometry", {{"type", "Polygon"}, {"coordinates", {f.ring}}}},
          {"bbox", {f.lon_min, f.lat_min, f.lon_max, f.lat_max}},
          {"properties", props},
          {"links",
           {{{"rel", "root"}, {"href", "../catalog.json"}, {"type", "application/json"}},
            {{"rel", "parent"}, {"href", "../catalog.json"}, {"type", "application/json"}}}},
          {"assets", std::move(assets)}};
}

// Slots this folder has from an earlier export but the store no longer publishes (pruned):
// their folders go, as they went from the store. Only folders whose item is canyon's (it has
// canyon:published_version) are touched. Returns how many.
int remove_unpublished(const std::string& out_dir, const std::set<std::string>& published,
                       const std::function<void(const std::string&)>& progress) {
  int removed = 0;
  for (const auto& entry : fs::directory_iterator(out_dir)) {
    if (!entry.is_directory() || entry.is_symlink()) continue;
    const std::string id = entry.path().filename().string();
    if (published.count(id)) continue;
    const fs::path item = entry.path() / (id + ".json");
    if (!fs::is_regular_file(item)) continue;
    std::ifstream in(item);
    const Json j = Json::parse(in, nullptr, false);
    if (!j.is_object() || !j.contains("properties") || !j["properties"].is_object() ||
        !j["properties"].contains("canyon:published_version"))
      continue;
    in.close();
    fs::remove_all(entry.path());
    ++removed;
    if (progress) progress(id + ": removed (no longer published in the store)");
  }
  return removed;
}

}  // namespace

ExportResult export_store(const std::string& store_dir, const std::string& out_dir,
                          const std::optional<store::SlotChoice>& only_slot,
                          const std::function<void(const std::string&)>& progress) {
  GDALAllRegister();
  const store::TileStore store = store::TileStore::open(store_dir);
  const store::GridDefinition g = store.grid();
  std::map<std::string, store::VariableDef> vars;
  for (const auto& v : store.variables()) vars[v.name] = v;
  // The slot asked for, before anything is written (throws naming the published ones).
  const std::optional<std::string> only_id =
      only_slot ? std::optional<std::string>(store.slot_at(*only_slot).id()) : std::nullopt;
  const Footprint footprint = footprint_of(g);

  fs::create_directories(out_dir);
  // One export at a time into a folder: a second one started beside it waits, then finds its
  // COGs up to date.
  const store::FileLock lock((fs::path(out_dir) / ".canyon-export.lock").string(), out_dir,
                             store::FileLock::Wait::Yes);
  // Marked under the lock, before any output: a second export started beside this one finds
  // the folder an export's (or, before the marker, only the lock: as good as empty) and waits.
  store::mark_output_folder(out_dir, "store export");
  ExportResult result;
  Json catalog_links =
      Json::array({{{"rel", "root"}, {"href", "./catalog.json"}, {"type", "application/json"}}});
  std::set<std::string> published;
  for (const store::PublishedSlot& slot : store.published_slots()) {
    const std::string& id = slot.id();
    published.insert(id);
    const fs::path slot_dir = fs::path(out_dir) / id;
    const std::string item_name = id + ".json";
    const Json item_link = {{"rel", "item"},
                            {"href", "./" + id + "/" + item_name},
                            {"type", "application/geo+json"},
                            {"title", id}};
    if (only_id && id != *only_id) {
      // Not exported this time: still catalogued if an earlier export wrote it.
      if (fs::exists(slot_dir / item_name)) catalog_links.push_back(item_link);
      continue;
    }
    Json assets = export_assets(store, slot, slot_dir, previous_item(slot_dir / item_name), vars,
                                g.resolution_m, progress, result);
    const Json item = stac_item(store, slot, g, footprint, std::move(assets));
    store::write_file_durably((slot_dir / item_name).string(), item.dump(2) + "\n");
    catalog_links.push_back(item_link);
    ++result.items;
  }
  result.slots_removed = remove_unpublished(out_dir, published, progress);
  const Json catalog = {
      {"type", "Catalog"},
      {"stac_version", kStacVersion},
      {"id", "canyon-" + fs::weakly_canonical(store_dir).filename().string()},
      {"description",
       "GNSS positioning error and contact-point maps (canyon), one item per published time "
       "slot, one Cloud-Optimised GeoTIFF per height layer and variable"},
      {"links", catalog_links}};
  store::write_file_durably((fs::path(out_dir) / "catalog.json").string(), catalog.dump(2) + "\n");
  return result;
}

}  // namespace canyon::gis
