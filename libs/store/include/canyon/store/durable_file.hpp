#pragma once
// Crash-safe file replacement: content goes to a temporary file beside `path` named with
// canyon's own prefix (".canyon-part." + the file name), is flushed to disk, and only then
// renamed over `path` (atomic on POSIX), after which the directory entry is flushed too. A crash
// at any point leaves either the old file or the new one, plus at worst that temporary file,
// which only canyon's own clean-up (of paths it knows) removes.

#include <string>

namespace canyon::store {

// The temporary file of `path`.
std::string part_path(const std::string& path);
// fsync(part), rename(part, path), fsync(dir of path). Throws std::runtime_error with errno text.
void commit_part(const std::string& path);
// Writes `content` durably to `path` through its temporary file.
void write_file_durably(const std::string& path, const std::string& content);
// Removes the temporary file of `path` left by an interrupted write; true if there was one.
bool remove_part_of(const std::string& path);

}  // namespace canyon::store
