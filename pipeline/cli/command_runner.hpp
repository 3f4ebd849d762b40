#pragma once
// The one place where what a subcommand throws becomes an exit status (README, "Exit status"),
// in the spirit of OSRM's tools (a function-try-block around each tool's body):
//   UsageError            2  the command line is wrong (a flag's value, a missing flag)
//   Interrupted         130  SIGINT/SIGTERM arrived; what was finished is kept
//   any std::exception    1  the input or the data is wrong (InputError names file and line)
// The message is printed once, as "canyon <cmd>: error: what". While a subcommand runs, GDAL's
// and PROJ's own diagnostics (PROJ reports through GDAL) go through the same channel with the
// same prefix instead of GDAL's bare "ERROR 1: ..." lines.

#include <CLI/CLI.hpp>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace canyon::cli {

class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// A run stopped by SIGINT/SIGTERM at a safe point (exit 130).
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Runs `parse` (code reading command-line values): anything it throws becomes a UsageError,
// its message prefixed with `what` ("--slot: ...") unless `what` is empty.
template <class Parse>
decltype(auto) as_usage(std::string_view what, Parse&& parse) {
  try {
    return parse();
  } catch (const UsageError&) {
    throw;
  } catch (const std::exception& e) {
    throw UsageError(what.empty() ? std::string(e.what()) : std::string(what) + ": " + e.what());
  }
}

// Runs a subcommand's body and returns its exit status: the body's own, or the status of what
// it threw (the table above), after printing "PROGRAM: error: what".
int run_command(const std::string& program, const std::function<int()>& body);

// Makes `body` the subcommand's action, run through run_command; its status lands in `result`.
void on_run(CLI::App* sub, std::string program, int& result, std::function<int()> body);

// Appends the exit-status table to the help of `app`'s every subcommand, at any depth.
void add_exit_status_help(CLI::App& app);

}  // namespace canyon::cli
