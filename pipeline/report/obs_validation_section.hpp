#pragma once
// The report's section for a `canyon validate --obs` directory (satellites.csv, epochs.csv,
// summary.json): each satellite's track on the sky coloured by the predicted class and, beside
// it, by the C/N0 the receiver measured; the measured residual against the predicted
// pseudorange error; predicted against measured C/N0; measured against predicted fix error over
// time; and summary.json's tables (visibility, classes, agreement, by system).

#include <sstream>
#include <string>

#include "obs_validation_reader.hpp"

namespace canyon::report {

using validate::is_obs_validation_dir;
using validate::ObsEpochRow;
using validate::ObsSatelliteRow;
using validate::ObsValidationSection;
using validate::read_obs_validation;

// Writes plots/obs_*.svg under `out_dir` and the section's HTML into `body`; returns how many
// plots it wrote.
int write_obs_validation_section(std::ostringstream& body, const ObsValidationSection& v,
                                 const std::string& out_dir);

}  // namespace canyon::report
