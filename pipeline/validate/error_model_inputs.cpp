#include "error_model_inputs.hpp"

#include <cmath>

#include "canyon/core/error.hpp"
#include "obs_validation_reader.hpp"

namespace canyon::validate {

ErrorModelInputs error_model_inputs(const std::vector<std::string>& dirs) {
  ErrorModelInputs in;
  for (const std::string& dir : dirs) {
    if (!is_obs_validation_dir(dir))
      throw InputError(dir + "/summary.json", 0,
                       "not a canyon validate --obs output (no \"observations\")");
    const ObsValidationSection v = read_obs_validation(dir);
    const auto& obs = v.summary["observations"];
    in.recordings.push_back(obs.value("file", dir));
    for (const ObsSatelliteRow& r : v.satellites) {
      ++in.rows;
      if (!r.tracked || !std::isfinite(r.residual_m)) continue;
      ++in.tracked;
      // The classes a prediction uses a signal in: what a protection level needs bounds for.
      const auto cls = parse_choice(receiver::kErrorClasses, r.cls);
      if (!cls) {
        ++in.unmodelled;
        continue;
      }
      in.samples.push_back({*cls, r.el_deg, r.pred_cn0_dbhz, r.residual_m});
    }
  }
  return in;
}

}  // namespace canyon::validate
