#pragma once
// Crash-safe file replacement: content goes to a temporary file beside `path` named with
// canyon's own prefix (".canyon-part." + the file name), is flushed to disk, and only then
// renamed over `path` (atomic on POSIX), after which the directory entry is flushed too. A crash
// at any point leaves either the old file or the new one, plus at worst that temporary file,
// which only canyon's own clean-up (of paths it knows) removes.

#include <fstream>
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

// A file too large to hold as one string, streamed to the temporary file of `path` and
// committed (commit_part) when complete; the temporary file is removed if it never is (an
// error, an interruption), so a failed run leaves neither a partial file nor a stale one.
class DurableStream {
 public:
  // Throws std::runtime_error when the temporary file cannot be created.
  explicit DurableStream(std::string path);
  ~DurableStream();
  DurableStream(const DurableStream&) = delete;
  DurableStream& operator=(const DurableStream&) = delete;
  std::ofstream& stream() { return out_; }
  // Throws std::runtime_error when the writes failed.
  void commit();

 private:
  std::string path_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace canyon::store
