#pragma once
// How a stage tells its caller what it is doing, in the spirit of GDAL's progress callbacks:
// stages never write to stderr themselves; the CLI provides a Reporter that prints lines and a
// progress bar (pipeline/cli/stderr_reporter.hpp), tests and other callers can collect or drop
// them, and the answer to a progress update is how a stage learns that it should stop.

#include <string_view>

namespace canyon {

enum class Severity { Info, Warning };

struct ProgressUpdate {
  std::string_view step;       // what is progressing, e.g. "canyon map"
  double done = 0, total = 0;  // in any unit of work (cells, requests)
  std::string_view detail;     // e.g. "3/40 units, 1.2e5 cells/s"
  bool last = false;           // the step's final update (done or stopped)
};

class Reporter {
 public:
  virtual ~Reporter() = default;
  // A line of the stage's story (what it loads, what it skips, its summary) or a warning.
  virtual void message(Severity severity, std::string_view text) = 0;
  // Returns false when the caller wants the stage to stop at its next safe point (an
  // interrupted map run keeps its finished units), as GDALProgressFunc returning FALSE does.
  virtual bool progress(const ProgressUpdate& update) = 0;

  void info(std::string_view text) { message(Severity::Info, text); }
  void warn(std::string_view text) { message(Severity::Warning, text); }
};

// Drops every message and never asks to stop.
Reporter& null_reporter();

}  // namespace canyon
