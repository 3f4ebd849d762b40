#pragma once
// What `canyon errormodel fit` fits: the tracked signals with a measured residual of each
// `canyon validate --obs` folder, as (predicted class, elevation, predicted C/N0, residual).

#include <string>
#include <vector>

#include "canyon/receiver/error_model.hpp"

namespace canyon::validate {

struct ErrorModelInputs {
  std::vector<receiver::ResidualSample> samples;
  std::vector<std::string> recordings;  // each folder's observation file (summary.json)
  long rows = 0;                        // satellite-signal-epochs read
  long tracked = 0;                     // of them tracked with a residual
  long unmodelled = 0;  // tracked, but the model predicts no usable path (blocked, diffracted)
};

// Throws InputError naming the file and line of a folder that is not a validate --obs output.
ErrorModelInputs error_model_inputs(const std::vector<std::string>& dirs);

}  // namespace canyon::validate
