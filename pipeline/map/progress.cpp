#include "progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace canyon::map {

Progress::Progress(std::string what, double total_cells, long total_units, bool enabled)
    : what_(std::move(what)),
      total_cells_(total_cells),
      total_units_(total_units),
      enabled_(enabled && total_units > 0),
      tty_(::isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {
  if (enabled_) draw(false);
}

void Progress::advance(double cells, long units) {
  done_cells_ += cells;
  done_units_ += units;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (enabled_ && (tty_ ? since > 0.2 : since > 10.0)) draw(false);
}

void Progress::finish() {
  if (enabled_) draw(true);
}

void Progress::draw(bool final) {
  last_ = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(last_ - start_).count();
  const double rate = elapsed > 0 ? done_cells_ / elapsed : 0;
  const double frac = total_cells_ > 0 ? done_cells_ / total_cells_ : 1;
  const double eta = rate > 0 ? (total_cells_ - done_cells_) / rate : NAN;
  char eta_text[32] = "--:--";
  if (std::isfinite(eta)) {
    const long s = std::lround(eta);
    std::snprintf(eta_text, sizeof eta_text, "%ld:%02ld", s / 60, s % 60);
  }
  if (tty_) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(frac * kWidth);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kWidth, '.');
    std::fprintf(stderr, "\r%s [%s] %3.0f%% %ld/%ld units, %.0f cells/s, ETA %s   %s",
                 what_.c_str(), bar.c_str(), 100 * frac, done_units_, total_units_, rate, eta_text,
                 final ? "\n" : "");
  } else {
    std::fprintf(stderr, "%s: %3.0f%% %ld/%ld units, %.0f cells/s, %.0f s elapsed, ETA %s\n",
                 what_.c_str(), 100 * frac, done_units_, total_units_, rate, elapsed, eta_text);
  }
  std::fflush(stderr);
}

}  // namespace canyon::map
