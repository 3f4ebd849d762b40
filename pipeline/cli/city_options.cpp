#include "city_options.hpp"

#include <CLI/CLI.hpp>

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
      ->check(CLI::PositiveNumber);
  c.add_option("--crs", f.target_crs, "Metric CRS to work in (default: UTM zone of the data)");
  c.add_option("--assume-crs", f.assume_crs, "CRS of layers that declare none");
}

}  // namespace canyon::cli
