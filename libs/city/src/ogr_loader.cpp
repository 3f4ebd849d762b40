// City model loading through OGR.
#include <gdal.h>
#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>

#include "canyon/city/city_model.hpp"
#include "canyon/city/height_text.hpp"
#include "canyon/core/error.hpp"
#include "footprint.hpp"

namespace canyon::city {
namespace {

struct DatasetCloser {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};
using DatasetPtr = std::unique_ptr<GDALDataset, DatasetCloser>;

DatasetPtr open_vector(const std::string& path) {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
  if (!std::filesystem::exists(path)) throw InputError(path, 0, "cannot open: no such file");
  // The GML driver would write a .gfs schema file next to the input (read-only in CI): tell it
  // not to. Other drivers get no options, so they do not warn about unknown ones.
  const char* gml_options[] = {"WRITE_GFS=NO", nullptr};
  GDALDriverH driver = GDALIdentifyDriverEx(path.c_str(), GDAL_OF_VECTOR, nullptr, nullptr);
  const bool is_gml = driver && std::string(GDALGetDriverShortName(driver)) == "GML";
  CPLErrorReset();
  auto* ds =
      static_cast<GDALDataset*>(GDALOpenEx(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr,
                                           is_gml ? gml_options : nullptr, nullptr));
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
    if (!std::isfinite(v) || v <= 0 || std::abs(v) == 9999.0) return std::nullopt;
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

}  // namespace

CityModel load_city(const std::vector<std::string>& files, const LoadOptions& options) {
  if (files.empty()) throw InputError("", 0, "no building files given");
  CityModel model;
  std::optional<geo::Crs> target;
  if (!options.target_crs.empty()) {
    try {
      target = geo::Crs::from_user_input(options.target_crs);
    } catch (const std::exception& e) {
      throw InputError("", 0, e.what());
    }
    if (!target->is_projected()) {
      throw InputError("", 0, "target CRS '" + options.target_crs + "' is not projected (metric)");
    }
  }
  std::set<std::string> seen_keys;
  std::map<std::string, int> id_uses;
  bool any_base_from_z = false;
  double lowest_z_base = 1e300;

  for (const auto& file : files) {
    DatasetPtr ds = open_vector(file);
    std::vector<OGRLayer*> layers;
    if (options.layers.empty()) {
      for (auto* l : ds->GetLayers()) layers.push_back(l);
    } else {
      for (const auto& name : options.layers) {
        OGRLayer* l = ds->GetLayerByName(name.c_str());
        if (!l) {
          throw InputError(file, 0, "no layer '" + name + "' (layers: " + layer_names(*ds) + ")");
        }
        layers.push_back(l);
      }
    }
    if (layers.empty()) throw InputError(file, 0, "no layers");
    const std::size_t buildings_before = model.buildings.size();

    for (OGRLayer* layer : layers) {
      const std::string lname = layer->GetName();
      if (layer->GetFeatureCount(TRUE) == 0) {
        throw InputError(file, 0, "layer '" + lname + "' is empty");
      }
      const OGRSpatialReference* layer_srs = layer->GetSpatialRef();
      OGRSpatialReference assumed;
      if (!layer_srs) {
        if (options.assume_crs.empty() ||
            assumed.SetFromUserInput(options.assume_crs.c_str()) != OGRERR_NONE) {
          throw InputError(file, 0,
                           "layer '" + lname +
                               "' has no CRS (no .prj / srsName): give the CRS it is in "
                               "(--assume-crs EPSG:...)");
        }
        layer_srs = &assumed;
      }
      OGRSpatialReference source(*layer_srs);
      source.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
      if (!target) target = choose_target(*layer, source, file);
      std::unique_ptr<OGRCoordinateTransformation> ct(
          OGRCreateCoordinateTransformation(&source, &target->ogr()));
      if (!ct) throw InputError(file, 0, "no transformation from layer '" + lname + "' CRS");

      OGRFeatureDefn* defn = layer->GetLayerDefn();
      LayerContext ctx{file, lname, options};
      ctx.height_field = options.height_attribute.empty()
                             ? find_field(defn, {"height", "measuredHeight", "Height",
                                                 "building:height", "HEIGHT"})
                             : defn->GetFieldIndex(options.height_attribute.c_str());
      if (!options.height_attribute.empty() && ctx.height_field < 0 &&
          options.height_source != HeightSource::Levels &&
          options.height_source != HeightSource::GeometryZ) {
        throw InputError(
            file, 0, "layer '" + lname + "' has no attribute '" + options.height_attribute + "'");
      }
      ctx.levels_field = defn->GetFieldIndex("building:levels");
      ctx.id_field = options.id_attribute.empty()
                         ? find_field(defn, {"id", "@id", "gml_id", "osm_id"})
                         : defn->GetFieldIndex(options.id_attribute.c_str());
      const bool layer_3d = OGR_GT_HasZ(layer->GetGeomType()) != 0;
      const bool any_source = ctx.height_field >= 0 ||
                              (options.levels_fallback && ctx.levels_field >= 0) || layer_3d ||
                              layer->GetGeomType() == wkbUnknown;
      if (!any_source) {
        throw InputError(
            file, 0,
            "layer '" + lname +
                "' has no height source: no height attribute (height, "
                "measuredHeight, Height), no building:levels and no Z (--height-attr)");
      }

      layer->ResetReading();
      for (auto& feature : *layer) {
        ++model.report.features_read;
        const long fid = static_cast<long>(feature->GetFID());
        std::string id = ctx.id_field >= 0 && feature->IsFieldSetAndNotNull(ctx.id_field)
                             ? feature->GetFieldAsString(ctx.id_field)
                             : lname + ":" + std::to_string(fid);
        OGRGeometry* geom = feature->GetGeometryRef();
        if (!geom || geom->IsEmpty() || !detail::is_polygonal(geom->getGeometryType())) {
          ++model.report.non_polygon_ignored;
          continue;
        }
        std::unique_ptr<OGRGeometry> g(geom->clone());
        if (g->transform(ct.get()) != OGRERR_NONE) {
          ++model.report.invalid_skipped;
          model.report.dropped.push_back({file, lname, fid, id, "cannot be reprojected"});
          continue;
        }
        detail::Extracted ex = detail::extract_footprints(*g);
        if (!ex.rejection.empty()) {
          ++model.report.invalid_skipped;
          model.report.dropped.push_back({file, lname, fid, id, ex.rejection});
          continue;
        }
        // Heights.
        const bool z_range = ex.has_z && ex.max_z - ex.min_z > 0.5;
        double base = ex.has_z ? ex.min_z : 0.0;
        std::optional<double> top;
        const auto from_attribute = [&]() -> std::optional<double> {
          if (auto h = field_height(*feature, ctx.height_field)) return base + *h;
          if (options.levels_fallback || options.height_source == HeightSource::Levels) {
            if (auto l = field_height(*feature, ctx.levels_field)) {
              return base + *l * options.storey_height_m;
            }
          }
          return std::nullopt;
        };
        switch (options.height_source) {
          case HeightSource::Auto:
            top = z_range ? std::optional<double>(ex.max_z) : from_attribute();
            break;
          case HeightSource::Attribute:
            top = from_attribute();
            break;
          case HeightSource::Levels:
            if (auto l = field_height(*feature, ctx.levels_field)) {
              top = base + *l * options.storey_height_m;
            }
            break;
          case HeightSource::GeometryZ:
            if (z_range) top = ex.max_z;
            break;
        }
        if (!top || *top <= base) {
          ++model.report.no_height_skipped;
          model.report.dropped.push_back({file, lname, fid, id, "no usable height"});
          continue;
        }
        const std::string key = footprint_key(id, ex.parts);
        if (!seen_keys.insert(key).second) {
          ++model.report.duplicates_dropped;
          model.report.dropped.push_back(
              {file, lname, fid, id, "duplicate (same id and geometry)"});
          continue;
        }
        if (!ex.repairs.empty()) {
          std::string what;
          for (const auto& r : ex.repairs) what += (what.empty() ? "" : "; ") + r;
          model.report.repaired.push_back({file, lname, fid, id, what});
        }
        if (ex.has_z) {
          any_base_from_z = true;
          lowest_z_base = std::min(lowest_z_base, base);
        }
        // Unique ids: a repeated id with another geometry gets its layer:fid appended.
        if (id_uses[id]++ > 0) id += "@" + lname + ":" + std::to_string(fid);
        for (std::size_t k = 0; k < ex.parts.size(); ++k) {
          Building b;
          b.id = ex.parts.size() == 1 ? id : id + "#" + std::to_string(k + 1);
          b.layer = lname;
          b.file = file;
          b.feature = fid;
          b.footprint = std::move(ex.parts[k]);
          b.base_m = base;
          b.top_m = *top;
          model.buildings.push_back(std::move(b));
        }
      }
    }
    if (model.buildings.size() == buildings_before) {
      throw InputError(file, 0, "no buildings loaded (all features skipped: see the report)");
    }
  }
  model.crs = *target;
  model.ground_elevation_m = any_base_from_z ? lowest_z_base : 0.0;
  model.report.buildings = model.buildings.size();
  return model;
}

}  // namespace canyon::city
