#pragma once
// The folders canyon's commands write their outputs into (validate, plan, report, store
// export) follow the map store's rule: a folder that does not exist yet, an empty one, or one an
// earlier run of the same command wrote. Never `/`, a home folder or a data folder given by
// mistake: `--out` the folder that holds the inputs would otherwise replace them.
//
// "Written by the command" is a marker file (kOutputMarker, holding the command's name) that
// the command leaves in the folder, or, for folders of older canyon versions, one of the
// command's own output files (the `signature`).

#include <string>
#include <vector>

namespace canyon::store {

inline constexpr const char* kOutputMarker = ".canyon-output";

// Throws std::runtime_error naming the folder and what is wrong: not a folder, or not empty
// and not the command's own. Canyon's temporary (".canyon-part.*") and lock (".canyon-*.lock")
// files do not count: a folder holding only those is one a concurrent run has just begun.
void check_output_folder(const std::string& dir, const std::string& command,
                         const std::vector<std::string>& signature);

// Creates the folder if needed and leaves the marker (durably).
void mark_output_folder(const std::string& dir, const std::string& command);

// Throws std::runtime_error when an output file would replace an input (the same file, however
// named: symbolic links and relative paths resolved).
void check_outputs_spare_inputs(const std::vector<std::string>& outputs,
                                const std::vector<std::string>& inputs);

}  // namespace canyon::store
