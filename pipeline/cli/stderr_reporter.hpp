#pragma once
// The CLI's Reporter: messages as "canyon <cmd>: text" lines on stderr, progress as a redrawn
// bar on a terminal or a line every 10 s in logs (cron, Slurm), with the time left; it asks the
// stage to stop once SIGINT or SIGTERM arrived (see watch_interrupts()).

#include <chrono>
#include <string>

#include "canyon/core/reporter.hpp"

namespace canyon::cli {

class StderrReporter final : public Reporter {
 public:
  // `prefix`: e.g. "canyon map"; `progress`: draw progress at all; `info`: print Info
  // messages (warnings are always printed).
  // The newest live reporter also prints the libraries' messages (library_message()).
  StderrReporter(std::string prefix, bool progress, bool info = true);
  ~StderrReporter() override;
  StderrReporter(const StderrReporter&) = delete;
  StderrReporter& operator=(const StderrReporter&) = delete;
  void message(Severity severity, std::string_view text) override;
  bool progress(const ProgressUpdate& update) override;

 private:
  std::string prefix_;
  bool show_progress_, show_info_, tty_;
  bool drawn_ = false;  // a tty bar is on the current line
  std::chrono::steady_clock::time_point start_, last_;
  StderrReporter* outer_ = nullptr;  // the next older live reporter
};

// A library's diagnostic (GDAL, PROJ) as a warning of the newest live StderrReporter (so it
// does not land inside a progress bar). Thread-safe: all StderrReporters' output is serialised.
void library_message(Severity severity, std::string_view text);

// Installs SIGINT/SIGTERM handlers (Slurm and Kubernetes stop jobs with SIGTERM); afterwards
// interrupted() tells whether one arrived.
void watch_interrupts();
bool interrupted();

}  // namespace canyon::cli
