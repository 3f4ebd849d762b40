#include "progress.hpp"

#include <cstdio>

namespace canyon::map {

Progress::Progress(std::string what, double total_cells, long total_units, Reporter& reporter)
    : what_(std::move(what)),
      total_cells_(total_cells),
      total_units_(total_units),
      reporter_(reporter),
      start_(std::chrono::steady_clock::now()) {
  if (total_units_ > 0) report(false);
}

void Progress::advance(double cells, long units) {
  done_cells_ += cells;
  done_units_ += units;
  report(false);
}

void Progress::finish() {
  if (total_units_ > 0) report(true);
}

void Progress::report(bool last) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  char detail[96];
  std::snprintf(detail, sizeof detail, "%ld/%ld units, %.0f cells/s", done_units_, total_units_,
                elapsed > 0 ? done_cells_ / elapsed : 0.0);
  if (!reporter_.progress({what_, done_cells_, total_cells_, detail, last})) stop_ = true;
}

}  // namespace canyon::map
