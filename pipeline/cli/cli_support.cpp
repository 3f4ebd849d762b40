#include "cli_support.hpp"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "canyon/core/numbers.hpp"
#include "canyon/store/output_folder.hpp"

namespace canyon::cli {

geo::Geodetic parse_lat_lon_height(const std::string& text) {
  std::vector<double> values;
  std::stringstream parts(text);
  std::string part;
  while (std::getline(parts, part, ',')) {
    const auto v = parse_double(part);
    if (!v || !std::isfinite(*v))
      throw std::invalid_argument("'" + part + "' is not a finite number in '" + text + "'");
    values.push_back(*v);
  }
  if (values.size() != 2 && values.size() != 3) {
    throw std::invalid_argument("expected LAT,LON[,H], got '" + text + "'");
  }
  if (values[0] < -90 || values[0] > 90) throw std::invalid_argument("latitude out of -90..90");
  if (values[1] < -180 || values[1] > 360)
    throw std::invalid_argument("longitude out of -180..360");
  return geo::Geodetic::from_degrees(values[0], values[1], values.size() == 3 ? values[2] : 0.0);
}

CLI::Validator finite_number() {
  return CLI::Validator(
      [](const std::string& text) {
        const auto v = parse_double(text);
        // CLI11 itself would read "nan" and "inf" (strtod); canyon's parser reads neither.
        return v && std::isfinite(*v) ? std::string() : "'" + text + "' is not a finite number";
      },
      "FINITE");
}

void add_integrity_budget_flags(CLI::App& app, receiver::IntegrityBudget& b) {
  app.add_option("--p-hmi", b.p_hmi, "With --error-model: horizontal integrity risk per epoch")
      ->check(finite_number() & CLI::Range(1e-12, 0.1));
  app.add_option("--p-fa", b.p_fa, "With --error-model: horizontal false-alarm allocation")
      ->check(finite_number() & CLI::Range(1e-12, 0.1));
  app.add_option("--p-sat", b.p_sat, "With --error-model: prior fault probability of a satellite")
      ->check(finite_number() & CLI::Range(0.0, 0.1));
  app.add_option("--p-const", b.p_const,
                 "With --error-model: prior fault probability of a constellation")
      ->check(finite_number() & CLI::Range(0.0, 0.1));
}

void claim_output_folder(const std::string& dir, const std::string& command,
                         const std::vector<std::string>& outputs,
                         const std::vector<std::string>& inputs) {
  store::check_output_folder(dir, command, {outputs.empty() ? std::string() : outputs.front()});
  std::vector<std::string> paths;
  for (const auto& name : outputs) paths.push_back((std::filesystem::path(dir) / name).string());
  store::check_outputs_spare_inputs(paths, inputs);
}

}  // namespace canyon::cli
