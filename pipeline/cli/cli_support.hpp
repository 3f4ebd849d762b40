#pragma once
// Shared pieces of the subcommands: option parsing helpers and the conventions every
// subcommand follows: messages "canyon <cmd>: error: FILE:LINE: problem" on stderr, and the
// exit status (README, "Exit status"): 0 done, 1 bad input or data, 2 bad usage, 130
// interrupted.

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "canyon/geo/ellipsoid.hpp"
#include "canyon/receiver/protection_level.hpp"

namespace canyon::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitBadInput = 1;
inline constexpr int kExitUsage = 2;
inline constexpr int kExitInterrupted = 130;

// "LAT,LON[,H]" in degrees and metres above the WGS 84 ellipsoid. Throws std::invalid_argument
// (also for nan or inf).
geo::Geodetic parse_lat_lon_height(const std::string& text);

// A check for a number option: not nan or inf (CLI::Range lets nan through: every comparison
// with it is false). Use before the range: finite_number() & CLI::Range(lo, hi).
CLI::Validator finite_number();

// --p-hmi, --p-fa, --p-sat, --p-const: the integrity budget of protection levels (with
// --error-model), defaults those of receiver::IntegrityBudget.
void add_integrity_budget_flags(CLI::App& app, receiver::IntegrityBudget& budget);

// Checks an output folder before any work is done (store/output_folder.hpp): new, empty or
// written by the same `command`, and none of its `outputs` (file names in it; the first one
// also tells an older canyon's output folder) the same file as one of `inputs`. Throws
// std::runtime_error saying why when it may not be written (exit 1).
void claim_output_folder(const std::string& dir, const std::string& command,
                         const std::vector<std::string>& outputs,
                         const std::vector<std::string>& inputs = {});

}  // namespace canyon::cli
