#include "qgis_style.hpp"

#include <sstream>
#include <vector>

namespace canyon::map {
namespace {

struct Class {
  const char* value;  // upper bound of the class (QGIS "discrete": value <= bound)
  const char* colour;
  const char* label;
};

std::string header() {
  return "<!DOCTYPE qgis PUBLIC 'http://mrcc.com/qgis.dtd' 'SYSTEM'>\n"
         "<qgis version=\"3.28.0\" styleCategories=\"AllStyleCategories\">\n  <pipe>\n";
}

std::string footer() {
  return "    <brightnesscontrast brightness=\"0\" contrast=\"0\" gamma=\"1\"/>\n"
         "    <huesaturation saturation=\"0\" colorizeOn=\"0\" grayscaleMode=\"0\"/>\n"
         "    <rasterresampler maxOversample=\"2\"/>\n  </pipe>\n  <blendMode>0</blendMode>\n"
         "</qgis>\n";
}

std::string pseudocolour(const std::vector<Class>& classes) {
  std::ostringstream o;
  o << header()
    << "    <rasterrenderer type=\"singlebandpseudocolor\" band=\"1\" opacity=\"1\" "
       "alphaBand=\"-1\" nodataColor=\"\" classificationMin=\"0\" classificationMax=\""
    << classes[classes.size() - 2].value << "\">\n"
    << "      <rastershader>\n        <colorrampshader colorRampType=\"DISCRETE\" "
       "classificationMode=\"3\" clip=\"0\" minimumValue=\"0\" maximumValue=\""
    << classes[classes.size() - 2].value << "\">\n";
  for (const Class& c : classes) {
    o << "          <item alpha=\"255\" value=\"" << c.value << "\" label=\"" << c.label
      << "\" color=\"" << c.colour << "\"/>\n";
  }
  o << "        </colorrampshader>\n      </rastershader>\n    </rasterrenderer>\n" << footer();
  return o.str();
}

}  // namespace

std::string qgis_style(const std::string& v) {
  if (v == "error_max_m" || v == "error_mean_m") {
    // The paper's reading of the maps: under 5 m is fine for a drone, over 60 m is red.
    return pseudocolour({{"5", "#1a9850", "0 - 5 m"},
                         {"10", "#91cf60", "5 - 10 m"},
                         {"20", "#d9ef8b", "10 - 20 m"},
                         {"40", "#fee08b", "20 - 40 m"},
                         {"60", "#fc8d59", "40 - 60 m"},
                         {"inf", "#d73027", "over 60 m"}});
  }
  if (v == "cp") {
    return pseudocolour({{"0", "#f7f7f7", "0"},
                         {"1", "#fddbc7", "1"},
                         {"2", "#f4a582", "2"},
                         {"4", "#d6604d", "3 - 4"},
                         {"8", "#b2182b", "5 - 8"},
                         {"inf", "#67001f", "over 8"}});
  }
  if (v == "n_sats_used") {
    return pseudocolour({{"4", "#d73027", "4 (minimum)"},
                         {"6", "#fc8d59", "5 - 6"},
                         {"9", "#fee08b", "7 - 9"},
                         {"14", "#91cf60", "10 - 14"},
                         {"inf", "#1a9850", "15 or more"}});
  }
  if (v == "hdop") {
    return pseudocolour({{"1", "#1a9850", "up to 1"},
                         {"2", "#91cf60", "1 - 2"},
                         {"5", "#fee08b", "2 - 5"},
                         {"10", "#fc8d59", "5 - 10"},
                         {"inf", "#d73027", "over 10"}});
  }
  if (v == "mask") {
    std::ostringstream o;
    o << header()
      << "    <rasterrenderer type=\"paletted\" band=\"1\" opacity=\"1\" alphaBand=\"-1\" "
         "nodataColor=\"\">\n      <colorPalette>\n"
      << "        <paletteEntry value=\"0\" color=\"#ffffff\" alpha=\"0\" label=\"fix at every "
         "epoch\"/>\n"
      << "        <paletteEntry value=\"1\" color=\"#7f7f7f\" alpha=\"255\" label=\"obstacle "
         "(inside a building)\"/>\n"
      << "        <paletteEntry value=\"2\" color=\"#000000\" alpha=\"255\" label=\"no fix at any "
         "epoch\"/>\n"
      << "        <paletteEntry value=\"4\" color=\"#ff7f00\" alpha=\"255\" label=\"no fix at some "
         "epochs\"/>\n"
      << "      </colorPalette>\n    </rasterrenderer>\n"
      << footer();
    return o.str();
  }
  return "";
}

}  // namespace canyon::map
