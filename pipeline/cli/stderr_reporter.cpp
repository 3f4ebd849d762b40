#include "stderr_reporter.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <mutex>

namespace canyon::cli {
namespace {
std::atomic<bool> g_interrupt{false};
// Serialises every reporter's output and guards the two pointers below.
std::recursive_mutex g_output;
StderrReporter* g_newest = nullptr;  // the chain of live reporters, through outer_
extern "C" void on_signal(int) {
  g_interrupt.store(true);
}
}  // namespace

void watch_interrupts() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

bool interrupted() {
  return g_interrupt.load();
}

StderrReporter::StderrReporter(std::string prefix, bool progress, bool info)
    : prefix_(std::move(prefix)),
      show_progress_(progress),
      show_info_(info),
      tty_(::isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {
  std::lock_guard lock(g_output);
  outer_ = g_newest;
  g_newest = this;
}

StderrReporter::~StderrReporter() {
  std::lock_guard lock(g_output);
  // Reporters usually live on the stack (the newest dies first), but unlink from anywhere.
  for (StderrReporter** link = &g_newest; *link; link = &(*link)->outer_) {
    if (*link == this) {
      *link = outer_;
      break;
    }
  }
}

void library_message(Severity severity, std::string_view text) {
  std::lock_guard lock(g_output);
  if (g_newest) {
    g_newest->message(severity, text);
  } else {
    std::fprintf(stderr, "warning: %.*s\n", static_cast<int>(text.size()), text.data());
  }
}

void StderrReporter::message(Severity severity, std::string_view text) {
  std::lock_guard lock(g_output);
  if (severity == Severity::Info && !show_info_) return;
  std::fprintf(stderr, "%s%s: %s%.*s\n", drawn_ ? "\n" : "", prefix_.c_str(),
               severity == Severity::Warning ? "warning: " : "", static_cast<int>(text.size()),
               text.data());
  drawn_ = false;
}

bool StderrReporter::progress(const ProgressUpdate& u) {
  const bool go_on = !interrupted();
  if (!show_progress_) return go_on;
  std::lock_guard lock(g_output);
  const auto now = std::chrono::steady_clock::now();
  const bool first = last_ == start_;
  const double since = std::chrono::duration<double>(now - last_).count();
  if (!u.last && !first && (tty_ ? since <= 0.2 : since <= 10.0)) return go_on;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const std::string step(u.step.empty() ? prefix_ : std::string(u.step));
  const std::string detail(u.detail);
  if (!(u.total > 0)) {  // no total known: the count and the time, no share or ETA
    std::fprintf(stderr, "%s%s: %s, %.0f s elapsed%s", tty_ ? "\r" : "", step.c_str(),
                 detail.c_str(), elapsed, tty_ && !u.last ? "   " : "\n");
    drawn_ = tty_ && !u.last;
    std::fflush(stderr);
    return go_on;
  }
  // A total from a file's header is an estimate: more work than it said is 100 %, ETA 0.
  const double frac = std::min(1.0, u.done / u.total);
  const double rate = elapsed > 0 ? u.done / elapsed : 0;
  const double eta = rate > 0 ? std::max(0.0, u.total - u.done) / rate : NAN;
  char eta_text[32] = "--:--";
  if (std::isfinite(eta)) {
    const long s = std::lround(eta);
    std::snprintf(eta_text, sizeof eta_text, "%ld:%02ld", s / 60, s % 60);
  }
  if (tty_) {
    constexpr int kWidth = 30;
    std::string bar(static_cast<std::size_t>(frac * kWidth), '#');
    bar.resize(kWidth, '.');
    std::fprintf(stderr, "\r%s [%s] %3.0f%% %s, ETA %s   %s", step.c_str(), bar.c_str(), 100 * frac,
                 detail.c_str(), eta_text, u.last ? "\n" : "");
    drawn_ = !u.last;
  } else {
    std::fprintf(stderr, "%s: %3.0f%% %s, %.0f s elapsed, ETA %s\n", step.c_str(), 100 * frac,
                 detail.c_str(), elapsed, eta_text);
  }
  std::fflush(stderr);
  return go_on;
}

}  // namespace canyon::cli
