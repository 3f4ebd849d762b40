#include "style_classes.hpp"

#include <limits>

namespace canyon::gis {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

const std::vector<StyleClass>& style_classes(const std::string& v) {
  // The paper's reading of the maps: under 5 m is fine for a drone, over 60 m is red.
  static const std::vector<StyleClass> error = {
      {5, "#1a9850", "0 - 5 m"},    {10, "#91cf60", "5 - 10 m"},  {20, "#d9ef8b", "10 - 20 m"},
      {40, "#fee08b", "20 - 40 m"}, {60, "#fc8d59", "40 - 60 m"}, {kInf, "#d73027", "over 60 m"}};
  static const std::vector<StyleClass> cp = {{0, "#f7f7f7", "0"},     {1, "#fddbc7", "1"},
                                             {2, "#f4a582", "2"},     {4, "#d6604d", "3 - 4"},
                                             {8, "#b2182b", "5 - 8"}, {kInf, "#67001f", "over 8"}};
  static const std::vector<StyleClass> sats = {{4, "#d73027", "4 (minimum)"},
                                               {6, "#fc8d59", "5 - 6"},
                                               {9, "#fee08b", "7 - 9"},
                                               {14, "#91cf60", "10 - 14"},
                                               {kInf, "#1a9850", "15 or more"}};
  static const std::vector<StyleClass> hdop = {{1, "#1a9850", "up to 1"},
                                               {2, "#91cf60", "1 - 2"},
                                               {5, "#fee08b", "2 - 5"},
                                               {10, "#fc8d59", "5 - 10"},
                                               {kInf, "#d73027", "over 10"}};
  // Ground elevation: steps fine enough for a city's relief (a valley of 20 m shows as two or
  // three classes), green low to brown high.
  static const std::vector<StyleClass> ground = {
      {0, "#1a9850", "0 m or below"},  {10, "#66bd63", "0 - 10 m"},
      {20, "#a6d96a", "10 - 20 m"},    {30, "#d9ef8b", "20 - 30 m"},
      {50, "#fee08b", "30 - 50 m"},    {100, "#fdae61", "50 - 100 m"},
      {250, "#d8843c", "100 - 250 m"}, {kInf, "#8c510a", "over 250 m"}};
  // Share of epochs without a fix.
  static const std::vector<StyleClass> nofix = {{0, "#1a9850", "always a fix"},
                                                {0.1, "#91cf60", "up to 10 %"},
                                                {0.25, "#fee08b", "10 - 25 %"},
                                                {0.5, "#fc8d59", "25 - 50 %"},
                                                {kInf, "#d73027", "over 50 %"}};
  // Protection levels: within the common urban-drone alert limits (10 to 50 m) green to yellow.
  static const std::vector<StyleClass> hpl = {
      {10, "#1a9850", "0 - 10 m"},     {25, "#91cf60", "10 - 25 m"},
      {50, "#d9ef8b", "25 - 50 m"},    {100, "#fee08b", "50 - 100 m"},
      {200, "#fc8d59", "100 - 200 m"}, {kInf, "#d73027", "over 200 m"}};
  // Share of epochs within the alert limit: anything short of always is a warning.
  static const std::vector<StyleClass> availability = {{0.5, "#d73027", "under 50 %"},
                                                       {0.9, "#fc8d59", "50 - 90 %"},
                                                       {0.99, "#fee08b", "90 - 99 %"},
                                                       {0.99999, "#91cf60", "99 % or more"},
                                                       {kInf, "#1a9850", "every epoch"}};
  static const std::vector<StyleClass> none;
  if (v == "error_max_m" || v == "error_mean_m" || v == "error_p50_m" || v == "error_p95_m")
    return error;
  if (v == "nofix_frac") return nofix;
  if (v == "hpl_p95_m" || v == "hpl_max_m") return hpl;
  if (v == "availability") return availability;
  if (v == "cp") return cp;
  if (v == "n_sats_used") return sats;
  if (v == "hdop") return hdop;
  if (v == "ground_m") return ground;
  return none;
}

const char* class_colour(const std::vector<StyleClass>& classes, double value) {
  for (const StyleClass& c : classes) {
    if (value <= c.upper) return c.colour;
  }
  return classes.empty() ? "#000000" : classes.back().colour;
}

}  // namespace canyon::gis
