#pragma once
// Error types shared by every canyon library.
//
// InputError is what a parser throws for bad outside input: it always carries the file, the
// 1-based line (0 when the problem is not tied to a line) and what is wrong, so the CLI can print
// "FILE:LINE: message" the way compilers and GDAL do.

#include <stdexcept>
#include <string>

namespace canyon {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, long line, std::string problem);

  const std::string& file() const noexcept { return file_; }
  long line() const noexcept { return line_; }
  const std::string& problem() const noexcept { return problem_; }

 private:
  std::string file_;
  long line_;
  std::string problem_;
};

}  // namespace canyon
