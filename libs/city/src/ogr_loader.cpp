// City model loading through OGR.
#include <gdal.h>
#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "canyon/city/city_model.hpp"
#include "canyon/city/height_text.hpp"
#include "canyon/core/error.hpp"
#include "canyon/core/numbers.hpp"
#include "canyon/geo/gis_open.hpp"
#include "footprint.hpp"
#include "kml_outline.hpp"
#include "solid_columns.hpp"

namespace canyon::city {
namespace {

struct DatasetCloser {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};
using DatasetPtr = std::unique_ptr<GDALDataset, DatasetCloser>;

DatasetPtr open_vector(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path, 0, "cannot open: no such file");
  CPLErrorReset();
  auto* ds = geo::open_gis_readonly(path, GDAL_OF_VECTOR);
  if (!ds) {
    const char* msg = CPLGetLastErrorMsg();
    throw InputError(path, 0,
                     std::string("not a vector dataset GDAL can read") +
                         (msg && *msg ? std::string(": ") + msg : std::string()));
  }
  return DatasetPtr(ds);
}

std::string layer_names(GDALDataset& ds) {
  std::string out;
  for (auto* layer : ds.GetLayers()) {
    if (!out.empty()) out += ", ";
    out += layer->GetName();
  }
  return out.empty() ? "none" : out;
}

int find_field(OGRFeatureDefn* defn, const std::vector<std::string>& names) {
  for (const auto& n : names) {
    const int i = defn->GetFieldIndex(n.c_str());
    if (i >= 0) return i;
  }
  return -1;
}

std::optional<double> field_height(OGRFeature& f, int index) {
  if (index < 0 || !f.IsFieldSetAndNotNull(index)) return std::nullopt;
  const OGRFieldType type = f.GetFieldDefnRef(index)->GetType();
  if (type == OFTReal || type == OFTInteger || type == OFTInteger64) {
    const double v = f.GetFieldAsDouble(index);
    // As for text heights: not finite, not positive, the 9999 sentinel or implausibly tall is
    // missing (docs/reliability.md).
    if (!std::isfinite(v) || v <= 0 || std::abs(v) == 9999.0 || v > kMaxPlausibleHeightM)
      return std::nullopt;
    return v;
  }
  return parse_height_text(f.GetFieldAsString(index));
}

std::string footprint_key(const std::string& id, const std::vector<Footprint>& parts) {
  std::ostringstream key;
  key.precision(4);
  key << std::fixed << id;
  for (const auto& p : parts) {
    for (const auto& v : p.outer) key << ';' << v.x << ',' << v.y;
    for (const auto& h : p.holes) {
      key << '|';
      for (const auto& v : h) key << ';' << v.x << ',' << v.y;
    }
  }
  return key.str();
}

struct LayerContext {
  const std::string& file;
  const std::string layer;
  const LoadOptions& options;
  int height_field = -1;
  int levels_field = -1;
  int id_field = -1;
  // Raised-structure hints (CityGML/PLATEAU class, OSM tags).
  int type_field = -1, bridge_field = -1, man_made_field = -1, min_height_field = -1,
      min_level_field = -1, layer_field = -1;
  // A KML source (kml_outline.hpp): rings whose altitude is the roof.
  bool kml = false;
  int altitude_mode_field = -1, extrude_field = -1;
};

// Chooses the model CRS from the first layer's extent when none is given.
geo::Crs choose_target(OGRLayer& layer, const OGRSpatialReference& source,
                       const std::string& file) {
  OGREnvelope env;
  if (layer.GetExtent(&env, TRUE) != OGRERR_NONE) {
    throw InputError(file, 0, std::string("layer '") + layer.GetName() + "' has no extent");
  }
  OGRSpatialReference wgs;
  wgs.importFromEPSG(4326);
  wgs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&source, &wgs));
  double x[2] = {env.MinX, env.MaxX}, y[2] = {env.MinY, env.MaxY};
  if (!ct || !ct->Transform(2, x, y)) {
    throw InputError(file, 0, "cannot transform the layer extent to WGS 84 to choose a UTM zone");
  }
  return geo::utm_for_area(std::min(x[0], x[1]), std::min(y[0], y[1]), std::max(x[0], x[1]),
                           std::max(y[0], y[1]));
}

std::optional<geo::Crs> requested_target(const LoadOptions& options) {
  if (options.target_crs.empty()) return std::nullopt;
  geo::Crs target = geo::Crs::wgs84();
  try {
    target = geo::Crs::from_user_input(options.target_crs);
  } catch (const std::exception& e) {
    throw InputError("", 0, e.what());
  }
  if (!target.is_projected())
    throw InputError("", 0, "target CRS '" + options.target_crs + "' is not projected (metric)");
  return target;
}

std::vector<OGRLayer*> selected_layers(GDALDataset& ds, const LoadOptions& options,
                                       const std::string& file) {
  std::vector<OGRLayer*> layers;
  if (options.layers.empty()) {
    for (auto* l : ds.GetLayers()) layers.push_back(l);
  } else {
    for (const auto& name : options.layers) {
      OGRLayer* l = ds.GetLayerByName(name.c_str());
      if (!l)
        throw InputError(file, 0, "no layer '" + name + "' (layers: " + layer_names(ds) + ")");
      layers.push_back(l);
    }
  }
  if (layers.empty()) throw InputError(file, 0, "no layers");
  return layers;
}

// The layer's attributes for heights and ids; throws when it offers no height at all.
LayerContext layer_context(OGRLayer& layer, const std::string& file, const LoadOptions& options,
                           bool kml) {
  const std::string lname = layer.GetName();
  OGRFeatureDefn* defn = layer.GetLayerDefn();
  LayerContext ctx{file, lname, options};
  ctx.kml = kml;
  if (kml) {
    ctx.altitude_mode_field = defn->GetFieldIndex("altitudeMode");
    ctx.extrude_field = defn->GetFieldIndex("extrude");
  }
  ctx.height_field =
      options.height_attribute.empty()
          ? find_field(defn, {"height", "measuredHeight", "Height", "building:height", "HEIGHT"})
          : defn->GetFieldIndex(options.height_attribute.c_str());
  if (!options.height_attribute.empty() && ctx.height_field < 0 &&
      options.height_source != HeightSource::Levels &&
      options.height_source != HeightSource::GeometryZ) {
    throw InputError(file, 0,
                     "layer '" + lname + "' has no attribute '" + options.height_attribute + "'");
  }
  ctx.levels_field = defn->GetFieldIndex("building:levels");
  ctx.type_field = find_field(defn, {"type", "class_name", "gml_class"});
  ctx.bridge_field = defn->GetFieldIndex("bridge");
  ctx.man_made_field = defn->GetFieldIndex("man_made");
  ctx.min_height_field = find_field(defn, {"min_height", "building:min_height"});
  ctx.min_level_field = defn->GetFieldIndex("building:min_level");
  ctx.layer_field = defn->GetFieldIndex("layer");
  ctx.id_field = options.id_attribute.empty()
                     ? find_field(defn, {"id", "@id", "gml_id", "osm_id", "Name", "name"})
                     : defn->GetFieldIndex(options.id_attribute.c_str());
  const bool layer_3d = OGR_GT_HasZ(layer.GetGeomType()) != 0 || kml;
  const bool any_source = ctx.height_field >= 0 ||
                          (options.levels_fallback && ctx.levels_field >= 0) || layer_3d ||
                          layer.GetGeomType() == wkbUnknown;
  if (!any_source) {
    throw InputError(file, 0,
                     "layer '" + lname +
                         "' has no height source: no height attribute (height, "
                         "measuredHeight, Height), no building:levels and no Z (--height-attr)");
  }
  return ctx;
}

// The feature's roof elevation by the chosen height source (base: its lowest Z, else 0).
std::optional<double> feature_top(OGRFeature& feature, const LayerContext& ctx,
                                  const detail::Extracted& ex, double base) {
  const LoadOptions& options = ctx.options;
  // A solid's Z range is its height; a footprint's is the slope of the ground under it.
  const bool z_range = ex.has_z && !ex.planar && ex.max_z - ex.min_z > 0.5;
  const auto from_attribute = [&]() -> std::optional<double> {
    if (auto h = field_height(feature, ctx.height_field)) return base + *h;
    if (options.levels_fallback || options.height_source == HeightSource::Levels) {
      if (auto l = field_height(feature, ctx.levels_field))
        return base + *l * options.storey_height_m;
    }
    return std::nullopt;
  };
  switch (options.height_source) {
    case HeightSource::Auto:
      return z_range ? std::optional<double>(ex.max_z) : from_attribute();
    case HeightSource::Attribute:
      return from_attribute();
    case HeightSource::Levels:
      if (auto l = field_height(feature, ctx.levels_field))
        return base + *l * options.storey_height_m;
      return std::nullopt;
    case HeightSource::GeometryZ:
      if (z_range) return ex.max_z;
      return std::nullopt;
  }
  return std::nullopt;
}

// Loads files one after another into one model: the CRS, de-duplication and unique ids span
// the files.
class Loader {
 public:
  explicit Loader(const LoadOptions& options)
      : options_(options), target_(requested_target(options)) {}

  void load_file(const std::string& file) {
    DatasetPtr ds = open_vector(file);
    const std::size_t before = model_.buildings.size();
    const bool kml = detail::is_kml_driver(ds->GetDriverName());
    for (OGRLayer* layer : selected_layers(*ds, options_, file)) load_layer(*layer, file, kml);
    if (model_.buildings.size() == before) {
      std::string why = "no buildings loaded (all features skipped: see the report)";
      if (kml && !model_.report.dropped.empty())
        why = "no buildings loaded: " + model_.report.dropped.back().what + " (placemark '" +
              model_.report.dropped.back().id + "', and every other one skipped)";
      throw InputError(file, 0, why);
    }
    if (kml && kml_absolute_ && options_.terrain.dem.empty() && !options_.terrain.ground_m) {
      throw InputError(file, 0,
                       "KML altitudeMode absolute gives the roofs above mean sea level but not the "
                       "ground: give it (--ground-m G, orthometric, or --terrain DEM)");
    }
  }

  CityModel finish() {
    model_.crs = *target_;
    model_.solids = std::make_shared<const std::vector<SolidFaces>>(std::move(solids_));
    model_.terrain = std::make_shared<const Terrain>(make_terrain());
    settle_on_terrain();
    model_.ground_elevation_m = model_.terrain->source() == GroundSource::Flat
                                    ? (any_base_from_z_ ? lowest_z_base_ : model_.terrain->min())
                                    : model_.terrain->min();
    model_.report.buildings = model_.buildings.size();
    return std::move(model_);
  }

 private:
  // The transformation from the layer's CRS (or --assume-crs) to the model's.
  std::unique_ptr<OGRCoordinateTransformation> to_model(OGRLayer& layer, const std::string& file) {
    const std::string lname = layer.GetName();
    const OGRSpatialReference* layer_srs = layer.GetSpatialRef();
    OGRSpatialReference assumed;
    if (!layer_srs) {
      if (options_.assume_crs.empty() ||
          assumed.SetFromUserInput(options_.assume_crs.c_str()) != OGRERR_NONE) {
        throw InputError(file, 0,
                         "layer '" + lname +
                             "' has no CRS (no .prj / srsName): give the CRS it is in "
                             "(--assume-crs EPSG:...)");
      }
      layer_srs = &assumed;
    }
    OGRSpatialReference source(*layer_srs);
    source.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    if (!target_) target_ = choose_target(layer, source, file);
    std::unique_ptr<OGRCoordinateTransformation> ct(
        OGRCreateCoordinateTransformation(&source, &target_->ogr()));
    if (!ct) throw InputError(file, 0, "no transformation from layer '" + lname + "' CRS");
    return ct;
  }

  void load_layer(OGRLayer& layer, const std::string& file, bool kml) {
    if (layer.GetFeatureCount(TRUE) == 0)
      throw InputError(file, 0, "layer '" + std::string(layer.GetName()) + "' is empty");
    const auto ct = to_model(layer, file);
    const LayerContext ctx = layer_context(layer, file, options_, kml);
    layer.ResetReading();
    for (auto& feature : layer) add_feature(*feature, ctx, *ct);
  }

  void drop(std::size_t& counter, const LayerContext& ctx, long fid, const std::string& id,
            const std::string& why) {
    ++counter;
    model_.report.dropped.push_back({ctx.file, ctx.layer, fid, id, why});
  }

  void add_feature(OGRFeature& feature, const LayerContext& ctx, OGRCoordinateTransformation& ct) {
    LoadReport& report = model_.report;
    ++report.features_read;
    const long fid = static_cast<long>(feature.GetFID());
    std::string id = ctx.id_field >= 0 && feature.IsFieldSetAndNotNull(ctx.id_field)
                         ? feature.GetFieldAsString(ctx.id_field)
                         : ctx.layer + ":" + std::to_string(fid);
    OGRGeometry* geom = feature.GetGeometryRef();
    detail::KmlOutline kml;
    if (ctx.kml && geom && !geom->IsEmpty() && wkbFlatten(geom->getGeometryType()) != wkbPoint) {
      kml = detail::kml_outline(feature, ctx.altitude_mode_field, ctx.extrude_field);
      if (!kml.polygons) return drop(report.invalid_skipped, ctx, fid, id, kml.rejection);
      geom = kml.polygons.get();
    }
    if (!geom || geom->IsEmpty() || !detail::is_polygonal(geom->getGeometryType())) {
      ++report.non_polygon_ignored;
      return;
    }
    // OSM's layer < 0: underground (a car park below a plaza), not an obstacle above ground.
    if (ctx.layer_field >= 0 && feature.IsFieldSetAndNotNull(ctx.layer_field) &&
        feature.GetFieldAsInteger(ctx.layer_field) < 0) {
      return drop(report.underground_skipped, ctx, fid, id, "underground (layer < 0)");
    }
    std::unique_ptr<OGRGeometry> g(geom->clone());
    if (g->transform(&ct) != OGRERR_NONE)
      return drop(report.invalid_skipped, ctx, fid, id, "cannot be reprojected");
    detail::Extracted ex =
        detail::extract_footprints(*g, {options_.solid_step_m, options_.solid_dz_m});
    if (!ex.rejection.empty()) return drop(report.invalid_skipped, ctx, fid, id, ex.rejection);
    const std::string structure = structure_of(feature, ctx);
    if (!ex.columns.empty()) return add_solid(std::move(ex), ctx, fid, id, structure);
    // KML: the rings' altitude is the roof (absolute: above mean sea level; relativeToGround:
    // the height), never the ground.
    const bool kml_absolute = ctx.kml && kml.altitude == detail::KmlAltitude::Absolute;
    const double kml_roof = ex.max_z;
    if (ctx.kml) {
      ex.ground_vertices.clear();
      ex.has_z = false;
    }
    const double base = ex.has_z ? ex.min_z : 0.0;
    const std::optional<double> top =
        ctx.kml ? std::optional<double>(kml_roof) : feature_top(feature, ctx, ex, base);
    if (!top || (!kml_absolute && *top <= base))
      return drop(report.no_height_skipped, ctx, fid, id, "no usable height");
    kml_absolute_ = kml_absolute_ || kml_absolute;
    if (!seen_keys_.insert(footprint_key(id, ex.parts)).second)
      return drop(report.duplicates_dropped, ctx, fid, id, "duplicate (same id and geometry)");
    if (!kml.repairs.empty()) ex.repairs.insert(ex.repairs.begin(), kml.repairs);
    if (!ex.repairs.empty()) {
      std::string what;
      for (const auto& r : ex.repairs) what += (what.empty() ? "" : "; ") + r;
      report.repaired.push_back({ctx.file, ctx.layer, fid, id, what});
    }
    if (ex.has_z) {
      any_base_from_z_ = true;
      lowest_z_base_ = std::min(lowest_z_base_, base);
    }
    // Unique ids: a repeated id with another geometry gets its layer:fid appended.
    if (id_uses_[id]++ > 0) id += "@" + ctx.layer + ":" + std::to_string(fid);
    const std::optional<double> min_height = min_height_of(feature, ctx);
    for (std::size_t k = 0; k < ex.parts.size(); ++k) {
      Building b;
      b.id = ex.parts.size() == 1 ? id : id + "#" + std::to_string(k + 1);
      b.layer = ctx.layer;
      b.file = ctx.file;
      b.feature = fid;
      b.footprint = std::move(ex.parts[k]);
      b.base_m = base;
      b.top_m = *top;
      b.structure = structure;
      model_.buildings.push_back(std::move(b));
      Origin o{ex.has_z, false, min_height};
      o.absolute_top = kml_absolute;
      if (!ex.ground_vertices.empty()) {  // the feature's own outline Z, with its first part
        o.ground_from_outline = true;
        o.ground_first = ground_vertices_.size();
        if (k == 0) {
          for (const auto& v : ex.ground_vertices) ground_vertices_.push_back({v[0], v[1], v[2]});
          o.ground_count = ex.ground_vertices.size();
        }
      }
      origin_.push_back(o);
    }
  }

  // "bridge" from a CityGML/PLATEAU class (brid:Bridge) or OSM's bridge=* / man_made=bridge.
  static std::string structure_of(OGRFeature& f, const LayerContext& ctx) {
    const auto text = [&](int i) {
      return i >= 0 && f.IsFieldSetAndNotNull(i) ? std::string(f.GetFieldAsString(i)) : "";
    };
    const std::string type = text(ctx.type_field), bridge = text(ctx.bridge_field);
    const bool is_bridge =
        type.find("Bridge") != std::string::npos || type.find("brid:") != std::string::npos ||
        (!bridge.empty() && bridge != "no") || text(ctx.man_made_field) == "bridge";
    return is_bridge ? "bridge" : "building";
  }

  // OSM's min_height (m) or building:min_level (storeys): the part starts that high.
  std::optional<double> min_height_of(OGRFeature& f, const LayerContext& ctx) const {
    if (auto h = field_height(f, ctx.min_height_field)) return h;
    if (auto l = field_height(f, ctx.min_level_field)) return *l * options_.storey_height_m;
    return std::nullopt;
  }

  // The columns of a decomposed LoD2 solid: one part each, with its own z-interval.
  void add_solid(detail::Extracted ex, const LayerContext& ctx, long fid, std::string id,
                 const std::string& structure) {
    LoadReport& report = model_.report;
    std::vector<Footprint> parts;
    for (const auto& c : ex.columns) parts.push_back(c.footprint);
    if (!seen_keys_.insert(footprint_key(id, parts) + "|solid").second) {
      ++report.duplicates_dropped;
      report.dropped.push_back({ctx.file, ctx.layer, fid, id, "duplicate (same id and geometry)"});
      return;
    }
    if (ex.odd_columns) {
      report.repaired.push_back(
          {ctx.file, ctx.layer, fid, id,
           std::to_string(ex.odd_columns) +
               " columns of an unclosed surface closed (crossings paired from "
               "the top, the lowest one a 1 m slab)"});
    }
    if (id_uses_[id]++ > 0) id += "@" + ctx.layer + ":" + std::to_string(fid);
    const int solid = static_cast<int>(solids_.size());
    solids_.push_back({id, std::move(ex.faces)});
    for (std::size_t k = 0; k < ex.columns.size(); ++k) {
      Building b;
      b.id = id + "#c" + std::to_string(k + 1);
      b.layer = ctx.layer;
      b.file = ctx.file;
      b.feature = fid;
      b.footprint = std::move(ex.columns[k].footprint);
      b.base_m = ex.columns[k].z_lo;
      b.top_m = ex.columns[k].z_hi;
      b.structure = structure;
      b.solid = solid;
      b.open_surface = ex.columns[k].open_surface;
      model_.buildings.push_back(std::move(b));
      origin_.push_back({true, true, std::nullopt});
    }
    report.solid_columns += ex.columns.size();
    any_base_from_z_ = true;
    lowest_z_base_ = std::min(lowest_z_base_, ex.min_z);
  }

  // What the loader knows of each building beyond the Building itself.
  struct Origin {
    bool base_from_z = false;          // its base is the source's Z (else 0)
    bool solid_part = false;           // a column of a decomposed LoD2 solid
    std::optional<double> min_height;  // OSM min_height / building:min_level
    // Its outline's vertices with their own Z in ground_vertices_ (a 3D footprint on a slope).
    bool ground_from_outline = false;
    std::size_t ground_first = 0, ground_count = 0;
    bool absolute_top = false;  // a KML roof above mean sea level, on whatever ground is there
  };

  Terrain make_terrain() const {
    const auto e = model_.extent();
    const double margin = 50;
    if (!options_.terrain.dem.empty()) {
      return Terrain::from_dem(options_.terrain, *target_, e.min_x - margin, e.min_y - margin,
                               e.max_x + margin, e.max_y + margin);
    }
    if (options_.terrain.ground_m)
      return Terrain::flat(
          *options_.terrain.ground_m,
          "a constant ground at " + format_g(*options_.terrain.ground_m, 6) + " m (given)");
    // The bases of what stands on the ground (not bridges, not solid parts) are ground points.
    std::vector<GroundPoint> points;
    for (std::size_t k = 0; k < model_.buildings.size(); ++k) {
      const Building& b = model_.buildings[k];
      const Origin& o = origin_[k];
      if (!o.base_from_z || o.solid_part || b.structure != "building" || o.min_height) continue;
      if (o.ground_from_outline) {
        points.insert(
            points.end(), ground_vertices_.begin() + static_cast<long>(o.ground_first),
            ground_vertices_.begin() + static_cast<long>(o.ground_first + o.ground_count));
        continue;
      }
      for (const auto& p : b.footprint.outer) points.push_back({p.x, p.y, b.base_m});
    }
    if (points.size() < 3) return Terrain::flat(any_base_from_z_ ? lowest_z_base_ : 0.0);
    const double span = std::max(e.max_x - e.min_x, e.max_y - e.min_y) + 2 * margin;
    return Terrain::from_points(points, e.min_x - margin, e.min_y - margin, e.max_x + margin,
                                e.max_y + margin, std::max(2.0, span / 2000));
  }

  // Buildings reach down to the lowest ground under them; raised structures (a base clearly
  // above the ground, or a source's min_height) keep their base. Heights of sources without
  // base elevations are above the ground.
  void settle_on_terrain() {
    const Terrain& t = *model_.terrain;
    for (std::size_t k = 0; k < model_.buildings.size(); ++k) {
      Building& b = model_.buildings[k];
      const Origin& o = origin_[k];
      const auto [g_lo, g_hi] = t.range_over(b.footprint);
      b.ground_m = g_lo;
      if (o.absolute_top) {
        if (b.top_m <= g_lo) {
          throw InputError(b.file, 0,
                           "placemark '" + b.id + "' (feature " + std::to_string(b.feature) +
                               "): its roof at " + format_g(b.top_m, 6) +
                               " m above mean sea level is not above its ground at " +
                               format_g(g_lo, 6) + " m");
        }
        b.raised = false;
        b.base_m = g_lo;
      } else if (!o.base_from_z) {
        const double height = b.top_m - b.base_m;  // the source's height above the ground
        // A min_height below the threshold (a low passage) or above the top (a tagging error)
        // leaves the part standing.
        const double lift = o.min_height.value_or(0.0);
        b.raised = lift > options_.raised_threshold_m && lift < height;
        b.base_m = g_lo + (b.raised ? lift : 0.0);
        b.top_m = g_lo + height;
      } else {
        b.raised = b.base_m > g_hi + options_.raised_threshold_m;
        if (!b.raised) b.base_m = std::min(b.base_m, g_lo);
      }
      ++(b.raised ? model_.report.raised : model_.report.standing);
    }
  }

  const LoadOptions& options_;
  std::optional<geo::Crs> target_;
  CityModel model_;
  std::vector<Origin> origin_;  // one per building
  std::vector<GroundPoint> ground_vertices_;
  std::vector<SolidFaces> solids_;
  std::set<std::string> seen_keys_;
  std::map<std::string, int> id_uses_;
  bool any_base_from_z_ = false;
  double lowest_z_base_ = 1e300;
  bool kml_absolute_ = false;
};

}  // namespace

CityModel load_city(const std::vector<std::string>& files, const LoadOptions& options) {
  if (files.empty()) throw InputError("", 0, "no building files given");
  Loader loader(options);
  for (const auto& file : files) loader.load_file(file);
  return loader.finish();
}

}  // namespace canyon::city
