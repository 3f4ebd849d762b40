#pragma once
// Reads a text file line by line, gunzipping transparently (zlib detects the gzip magic), and
// keeps the 1-based line number for error messages. Not thread-safe; one reader per thread.

#include <memory>
#include <string>
#include <string_view>

namespace canyon {

class LineReader {
 public:
  // Throws InputError if the file cannot be opened.
  explicit LineReader(std::string path);
  ~LineReader();
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  // Reads the next line without its terminator ("\n" or "\r\n"). Returns false at end of file.
  // Throws InputError on a read or decompression error, or on a NUL byte (binary garbage).
  bool next(std::string& line);

  long line_number() const noexcept { return line_number_; }
  const std::string& path() const noexcept { return path_; }

  // Throws InputError for the current line.
  [[noreturn]] void fail(const std::string& problem) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
  long line_number_ = 0;
};

// Reads the first `max_bytes` decompressed bytes of a file (for content sniffing).
std::string read_head(const std::string& path, std::size_t max_bytes);

}  // namespace canyon
