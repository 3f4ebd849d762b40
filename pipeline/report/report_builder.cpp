#include "report_builder.hpp"

#include <chrono>

#include "report_data.hpp"
#include "report_html.hpp"

namespace canyon::report {

ReportOutcome write_report(const ReportOptions& o, Reporter& reporter) {
  if (o.store_dir.empty()) {  // a validation directory alone
    std::optional<ValidationSection> sites;
    std::optional<ObsValidationSection> obs;
    read_validation_dir(o.validation_dir, sites, obs);
    return render_validation_report(sites, obs, o, reporter);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const ReportData data = gather_report(o, reporter);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return render_report(data, o, reporter, seconds);
}

}  // namespace canyon::report
