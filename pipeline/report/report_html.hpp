#pragma once
// Renders gathered report data (report_data.hpp): the map PNGs, the SVG plots and index.html.

#include "report_data.hpp"

namespace canyon::report {

ReportOutcome render_report(const ReportData& data, const ReportOptions& options,
                            Reporter& reporter, double gather_seconds);

// A report of a validation directory alone (canyon report --validation DIR, no --store):
// the validation section and the facts of the run that wrote it.
ReportOutcome render_validation_report(const std::optional<ValidationSection>& sites,
                                       const std::optional<ObsValidationSection>& obs,
                                       const ReportOptions& options, Reporter& reporter);

}  // namespace canyon::report
