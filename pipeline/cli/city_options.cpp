#include "city_options.hpp"

#include <CLI/CLI.hpp>

#include "cli_support.hpp"

namespace canyon::cli {

city::LoadOptions CityLoadFlags::to_options() const {
  city::LoadOptions o;
  o.layers = layers;
  o.height_attribute = height_attribute;
  o.storey_height_m = storey_height_m;
  o.target_crs = target_crs;
  o.assume_crs = assume_crs;
  if (height_source == "attribute") o.height_source = city::HeightSource::Attribute;
  if (height_source == "levels") o.height_source = city::HeightSource::Levels;
  if (height_source == "z") o.height_source = city::HeightSource::GeometryZ;
  o.terrain.dem = terrain;
  o.terrain.dem_vertical = city::vertical_reference_from_string(terrain_vertical);
  o.terrain.model_vertical = city::vertical_reference_from_string(model_vertical);
  o.terrain.geoid = geoid;
  o.terrain.ground_m = ground_m;
  o.raised_threshold_m = raised_threshold_m;
  o.solid_step_m = solid_step_m;
  return o;
}

void add_city_load_flags(CLI::App& c, CityLoadFlags& f) {
  c.add_option("--layer", f.layers, "Layer(s) to read (default: all)");
  c.add_option("--height-attr", f.height_attribute,
               "Height attribute (default: height, measuredHeight, Height, building:height)");
  c.add_option(
       "--height-source", f.height_source,
       "auto (geometry Z range, else attribute, else building:levels), attribute, levels, z")
      ->check(CLI::IsMember({"auto", "attribute", "levels", "z"}));
  c.add_option("--storey-height", f.storey_height_m, "Metres per building:levels storey")
      ->check(finite_number() & CLI::PositiveNumber);
  c.add_option("--crs", f.target_crs, "Metric CRS to work in (default: UTM zone of the data)");
  c.add_option("--assume-crs", f.assume_crs, "CRS of layers that declare none");
  auto* dem = c.add_option("--terrain", f.terrain,
                           "DEM/DTM (any GDAL raster) of the ground; default: a TIN through the "
                           "buildings' base elevations when the sources have them, else flat");
  c.add_option("--ground-m", f.ground_m,
               "A constant ground elevation [m, the building sources' vertical reference] "
               "instead of a DEM or the TIN (what KML roofs above mean sea level stand on)")
      ->check(finite_number() & CLI::Range(-500.0, 9000.0))
      ->excludes(dem);
  c.add_option("--terrain-vertical", f.terrain_vertical,
               "Heights of the DEM: orthometric (above the geoid) or ellipsoidal")
      ->check(CLI::IsMember({"orthometric", "ellipsoidal"}));
  c.add_option("--model-vertical", f.model_vertical,
               "Heights of the building sources: orthometric (city models) or ellipsoidal")
      ->check(CLI::IsMember({"orthometric", "ellipsoidal"}));
  c.add_option("--geoid", f.geoid,
               "Geoid grid converting between the two (a PROJ grid name or a file path)");
  c.add_option("--raised-threshold", f.raised_threshold_m,
               "A base this far [m] above the ground under it makes a raised structure")
      ->check(finite_number() & CLI::Range(0.0, 1000.0));
  c.add_option("--solid-step", f.solid_step_m,
               "Column step [m] of LoD2 solids decomposed into prisms")
      ->check(finite_number() & CLI::Range(0.1, 100.0));
}

}  // namespace canyon::cli
