#pragma once
// Crash-safe file replacement: content goes to `<path>.part`, is flushed to disk, and only then
// renamed over `path` (atomic on POSIX), after which the directory entry is flushed too. A crash
// at any point leaves either the old file or the new one, plus at worst a stray `.part` file.

#include <string>

namespace canyon::store {

std::string part_path(const std::string& path);
// fsync(part), rename(part, path), fsync(dir of path). Throws std::runtime_error with errno text.
void commit_part(const std::string& path);
// Writes `content` durably to `path` through a .part file.
void write_file_durably(const std::string& path, const std::string& content);
// Removes `*.part` files left by an interrupted run under `dir` (recursively); returns how many.
std::size_t remove_stray_parts(const std::string& dir);

}  // namespace canyon::store
