#pragma once
// Renders gathered report data (report_data.hpp): the map PNGs, the SVG plots and index.html.

#include "report_data.hpp"

namespace canyon::report {

ReportOutcome render_report(const ReportData& data, const ReportOptions& options,
                            Reporter& reporter, double gather_seconds);

}  // namespace canyon::report
