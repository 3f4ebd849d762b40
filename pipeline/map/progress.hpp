#pragma once
// Progress on stderr: a redrawn bar on a terminal, a line every few seconds otherwise (logs of
// cron and Slurm jobs), with units done, cells/s and the time left.

#include <chrono>
#include <string>

namespace canyon::map {

class Progress {
 public:
  Progress(std::string what, double total_cells, long total_units, bool enabled);
  void advance(double cells, long units = 1);
  void finish();

 private:
  void draw(bool final);
  std::string what_;
  double total_cells_, done_cells_ = 0;
  long total_units_, done_units_ = 0;
  bool enabled_, tty_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace canyon::map
