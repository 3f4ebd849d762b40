#include "qgis_style.hpp"

#include <cmath>
#include <sstream>
#include <vector>

#include "style_classes.hpp"

namespace canyon::gis {
namespace {

std::string bound(double v) {
  if (std::isinf(v)) return "inf";
  std::ostringstream o;
  o << v;
  return o.str();
}

std::string pipe_tail() {
  return "    <brightnesscontrast brightness=\"0\" contrast=\"0\" gamma=\"1\"/>\n"
         "    <huesaturation saturation=\"0\" colorizeOn=\"0\" grayscaleMode=\"0\"/>\n"
         "    <rasterresampler maxOversample=\"2\"/>\n";
}

// QGIS "discrete" shading: a value takes the colour of the first class whose bound it does not
// exceed, as style_classes() defines.
std::string pseudocolour(const std::vector<StyleClass>& classes) {
  std::ostringstream o;
  const std::string top = bound(classes[classes.size() - 2].upper);
  o << "    <rasterrenderer type=\"singlebandpseudocolor\" band=\"1\" opacity=\"1\" "
       "alphaBand=\"-1\" nodataColor=\"\" classificationMin=\"0\" classificationMax=\""
    << top << "\">\n"
    << "      <rastershader>\n        <colorrampshader colorRampType=\"DISCRETE\" "
       "classificationMode=\"3\" clip=\"0\" minimumValue=\"0\" maximumValue=\""
    << top << "\">\n";
  for (const StyleClass& c : classes) {
    o << "          <item alpha=\"255\" value=\"" << bound(c.upper) << "\" label=\"" << c.label
      << "\" color=\"" << c.colour << "\"/>\n";
  }
  o << "        </colorrampshader>\n      </rastershader>\n    </rasterrenderer>\n" << pipe_tail();
  return o.str();
}

std::string mask_palette() {
  std::ostringstream o;
  o << "    <rasterrenderer type=\"paletted\" band=\"1\" opacity=\"1\" alphaBand=\"-1\" "
       "nodataColor=\"\">\n      <colorPalette>\n"
    << "        <paletteEntry value=\"0\" color=\"#ffffff\" alpha=\"0\" label=\"fix at every "
       "epoch\"/>\n"
    << "        <paletteEntry value=\"1\" color=\"" << kObstacleColour
    << "\" alpha=\"255\" label=\"obstacle (inside a building)\"/>\n"
    << "        <paletteEntry value=\"2\" color=\"" << kNoFixColour
    << "\" alpha=\"255\" label=\"no fix at any epoch\"/>\n"
    << "        <paletteEntry value=\"4\" color=\"" << kPartialFixColour
    << "\" alpha=\"255\" label=\"no fix at some epochs\"/>\n"
    << "      </colorPalette>\n    </rasterrenderer>\n"
    << pipe_tail();
  return o.str();
}

}  // namespace

std::string qgis_pipe(const std::string& v) {
  std::string body;
  if (const auto& classes = style_classes(v); !classes.empty()) {
    body = pseudocolour(classes);
  } else if (v == "mask") {
    body = mask_palette();
  } else {
    return "";
  }
  return "  <pipe>\n" + body + "  </pipe>\n";
}

std::string qgis_style(const std::string& v) {
  const std::string pipe = qgis_pipe(v);
  if (pipe.empty()) return "";
  return "<!DOCTYPE qgis PUBLIC 'http://mrcc.com/qgis.dtd' 'SYSTEM'>\n"
         "<qgis version=\"" +
         std::string(kQgisVersion) + "\" styleCategories=\"AllStyleCategories\">\n" + pipe +
         "  <blendMode>0</blendMode>\n</qgis>\n";
}

}  // namespace canyon::gis
