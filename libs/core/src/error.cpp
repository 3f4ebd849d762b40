#include "canyon/core/error.hpp"

#include <string_view>

namespace canyon {
namespace {
std::string format(const std::string& file, long line, const std::string& problem) {
  std::string out;
  out.reserve(file.size() + problem.size() + 24);
  out.append(file.empty() ? std::string_view("<input>") : std::string_view(file));
  if (line > 0) out.append(":").append(std::to_string(line));
  out.append(": ").append(problem);
  return out;
}
}  // namespace

InputError::InputError(std::string file, long line, std::string problem)
    : std::runtime_error(format(file, line, problem)),
      file_(std::move(file)),
      line_(line),
      problem_(std::move(problem)) {}

}  // namespace canyon
