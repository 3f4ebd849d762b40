#pragma once
// Building-loading flags shared by every subcommand that reads a city model.

#include <optional>
#include <string>
#include <vector>

#include "canyon/city/city_model.hpp"

namespace CLI {
class App;
}

namespace canyon::cli {

struct CityLoadFlags {
  std::vector<std::string> layers;
  std::string height_attribute;
  std::string height_source = "auto";
  double storey_height_m = 3.0;
  std::string target_crs;
  std::string assume_crs;
  std::string terrain, terrain_vertical = "orthometric", model_vertical = "orthometric";
  std::string geoid = "egm96_15.gtx";
  double raised_threshold_m = 2.5, solid_step_m = 1.0;
  std::optional<double> ground_m;

  city::LoadOptions to_options() const;
};

void add_city_load_flags(CLI::App& command, CityLoadFlags& flags);

}  // namespace canyon::cli
