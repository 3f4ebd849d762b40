#include "qgis_project.hpp"

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "canyon/core/markup.hpp"
#include "canyon/geo/crs.hpp"
#include "canyon/store/store_types.hpp"
#include "qgis_style.hpp"

namespace canyon::gis {
namespace {
namespace fs = std::filesystem;

struct Layer {
  std::string id, name, source, provider, type;  // type: raster | vector
  std::string geometry;                          // vector layers: Polygon
  std::string body;                              // renderer XML
  std::string srs;                               // <spatialrefsys> of the source, or empty
};

std::string srs_xml(const std::string& wkt, int epsg, const std::string& name,
                    const std::string& indent) {
  std::ostringstream o;
  o << indent << "<spatialrefsys nativeFormat=\"Wkt\">\n"
    << indent << "  <wkt>" << escape_markup(wkt) << "</wkt>\n";
  if (epsg > 0) {
    o << indent << "  <srid>" << epsg << "</srid>\n"
      << indent << "  <authid>EPSG:" << epsg << "</authid>\n";
  }
  o << indent << "  <description>" << escape_markup(name) << "</description>\n"
    << indent << "</spatialrefsys>\n";
  return o.str();
}

// The CRS the layer's source declares (never the grid's by assumption: a GeoJSON of buildings
// is in EPSG:4326 whatever the grid), empty when the source declares none or cannot be read
// now (QGIS then reports the layer itself).
std::string source_srs_xml(const std::string& path, const std::string& layer,
                           const std::string& indent) {
  try {
    const auto crs = geo::Crs::of_dataset(path, layer);
    if (!crs) return "";
    return srs_xml(crs->to_wkt(), crs->epsg().value_or(0), crs->name(), indent);
  } catch (const std::exception&) {
    return "";
  }
}

// A single-symbol polygon renderer: `fill` (or none) with an outline.
std::string polygon_renderer(const std::string& fill, const std::string& outline) {
  std::ostringstream o;
  o << "      <renderer-v2 type=\"singleSymbol\" symbollevels=\"0\" enableorderby=\"0\" "
       "forceraster=\"0\">\n"
    << "        <symbols>\n          <symbol type=\"fill\" name=\"0\" alpha=\"1\" "
       "clip_to_extent=\"1\" force_rhr=\"0\">\n"
    << "            <layer class=\"SimpleFill\" enabled=\"1\" locked=\"0\" pass=\"0\">\n"
    << "              <Option type=\"Map\">\n"
    << "                <Option name=\"color\" type=\"QString\" value=\"" << fill << "\"/>\n"
    << "                <Option name=\"style\" type=\"QString\" value=\""
    << (fill.empty() ? "no" : "solid") << "\"/>\n"
    << "                <Option name=\"outline_color\" type=\"QString\" value=\"" << outline
    << "\"/>\n"
    << "                <Option name=\"outline_width\" type=\"QString\" value=\"0.26\"/>\n"
    << "              </Option>\n            </layer>\n          </symbol>\n        </symbols>\n"
    << "      </renderer-v2>\n";
  return o.str();
}

}  // namespace

std::string QgisDecorations::mosaic_style(const std::string& variable) const {
  return qgis_style(variable);
}

std::shared_ptr<const store::StoreDecorations> qgis_decorations() {
  static const auto d = std::make_shared<const QgisDecorations>();
  return d;
}

std::string QgisDecorations::project(const store::TileStore& store) const {
  const store::GridDefinition grid = store.grid();
  std::vector<Layer> top_layers;
  // Buildings of the latest run (inputs_json entries with role "buildings").
  const auto runs = store.runs();
  if (!runs.empty()) {
    const auto inputs = nlohmann::json::parse(runs.back().info.inputs_json, nullptr, false);
    int k = 0;
    for (const auto& in : inputs.is_array() ? inputs : nlohmann::json::array()) {
      if (in.value("role", "") != "buildings") continue;
      const std::string path = in.value("path", "");
      top_layers.push_back({"buildings_" + std::to_string(k++),
                            "buildings: " + fs::path(path).filename().string(),
                            store.relative_to_store(path), "ogr", "vector", "Polygon",
                            polygon_renderer("190,190,190,255", "90,90,90,255"),
                            source_srs_xml(path, "", "        ")});
    }
  }
  top_layers.push_back({"tiles", "tile grid",
                        store.relative_to_store(store.index_file()) + "|layername=tiles", "ogr",
                        "vector", "Polygon", polygon_renderer("", "35,35,200,255"),
                        source_srs_xml(store.index_file(), "tiles", "        ")});

  std::ostringstream tree, layers;
  auto add_layer = [&](const Layer& l, bool visible, const std::string& indent) {
    tree << indent << "<layer-tree-layer id=\"" << escape_markup(l.id) << "\" name=\""
         << escape_markup(l.name) << "\" source=\"" << escape_markup(l.source)
         << "\" providerKey=\"" << l.provider << "\" checked=\""
         << (visible ? "Qt::Checked" : "Qt::Unchecked") << "\" expanded=\"0\"/>\n";
    layers << "    <maplayer type=\"" << l.type << "\"";
    if (!l.geometry.empty()) layers << " geometry=\"" << l.geometry << "\"";
    layers << ">\n      <id>" << escape_markup(l.id) << "</id>\n      <datasource>"
           << escape_markup(l.source) << "</datasource>\n      <layername>" << escape_markup(l.name)
           << "</layername>\n";
    if (!l.srs.empty()) layers << "      <srs>\n" << l.srs << "      </srs>\n";
    layers << "      <provider>" << l.provider << "</provider>\n" << l.body << "    </maplayer>\n";
  };
  for (const Layer& l : top_layers) add_layer(l, true, "    ");

  bool first_slot = true;
  for (const store::PublishedSlot& slot : store.published_slots()) {
    const store::SlotState& st = slot.state();
    tree << "    <layer-tree-group name=\"" << escape_markup(st.slot.id) << "\" checked=\""
         << (first_slot ? "Qt::Checked" : "Qt::Unchecked") << "\" expanded=\"1\">\n";
    bool has_p95 = false;
    for (const store::PublishedLayer& layer : slot.layers())
      has_p95 = has_p95 || layer.has("error_p95_m");
    for (const store::PublishedLayer& layer : slot.layers()) {
      if (layer.variables().empty()) continue;
      const std::string& label = layer.height().label;
      tree << "      <layer-tree-group name=\"" << escape_markup(label)
           << "\" checked=\"Qt::Checked\" expanded=\"0\">\n";
      for (const std::string& variable : layer.variables()) {
        // Only the error layer the planner reads by default (the slot's 95th percentile; the
        // worst error in stores written before it) of the lowest height of the first slot
        // starts visible.
        const bool visible = first_slot && &layer == &slot.layers().front() &&
                             variable == (has_p95 ? "error_p95_m" : "error_max_m");
        // A pipe (renderer) per variable; raw mosaics (e.g. an unknown variable) get GDAL's
        // default grey rendering.
        const std::string mosaic = store::TileStore::stable_mosaic(layer.relative_path(variable));
        add_layer({"mosaic_" + st.slot.id + "_" + label + "_" + variable,
                   variable + " " + label + " " + st.slot.id, "./" + mosaic, "gdal", "raster", "",
                   qgis_pipe(variable), source_srs_xml(store.absolute(mosaic), "", "        ")},
                  visible, "        ");
      }
      tree << "      </layer-tree-group>\n";
    }
    tree << "    </layer-tree-group>\n";
    first_slot = false;
  }

  std::ostringstream o;
  o << "<!DOCTYPE qgis PUBLIC 'http://mrcc.com/qgis.dtd' 'SYSTEM'>\n"
    << "<qgis projectname=\"canyon store\" version=\"" << kQgisVersion << "\">\n"
    << "  <title>canyon store "
    << escape_markup(fs::weakly_canonical(store.dir()).filename().string()) << "</title>\n"
    << "  <projectCrs>\n"
    << srs_xml(grid.crs_wkt, grid.srs_id, grid.srs_name, "    ") << "  </projectCrs>\n"
    << "  <layer-tree-group>\n    <customproperties/>\n"
    << tree.str() << "  </layer-tree-group>\n"
    << "  <projectlayers>\n"
    << layers.str() << "  </projectlayers>\n"
    << "  <properties>\n    <Paths>\n      <Absolute type=\"bool\">false</Absolute>\n"
    << "    </Paths>\n"
    // Without it QGIS ignores <projectCrs> and the project has no CRS.
    << "    <SpatialRefSys>\n      <ProjectionsEnabled type=\"int\">1</ProjectionsEnabled>\n"
    << "    </SpatialRefSys>\n  </properties>\n"
    << "</qgis>\n";
  return o.str();
}

}  // namespace canyon::gis
