#pragma once
// Progress of the map stage's units, reported to the caller's Reporter: units done, cells/s;
// the reporter draws it (a bar on a terminal, lines in logs) and says when to stop.

#include <chrono>
#include <string>

#include "canyon/core/reporter.hpp"

namespace canyon::map {

class Progress {
 public:
  Progress(std::string what, double total_cells, long total_units, Reporter& reporter);
  void advance(double cells, long units = 1);
  void finish();
  bool stop_requested() const { return stop_; }

 private:
  void report(bool last);
  std::string what_;
  double total_cells_, done_cells_ = 0;
  long total_units_, done_units_ = 0;
  Reporter& reporter_;
  bool stop_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace canyon::map
