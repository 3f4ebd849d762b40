#pragma once
// Helpers shared by the fuzz targets: most canyon parsers read files (they report file:line),
// so each input is written to a per-process scratch file first; and the exceptions a parser is
// allowed to throw on bad input (anything else, a crash or a sanitizer report, is a bug).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "canyon/core/error.hpp"

namespace canyon::fuzz {

// Writes the input to /dev/shm (or /tmp) under `name` + the pid; returns the path.
inline std::string write_input(const std::uint8_t* data, std::size_t size, const char* name) {
  static const std::string dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
  const std::string path = dir + "/canyon-fuzz-" + std::to_string(getpid()) + "-" + name;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

// Runs `parse`, accepting the documented error types of bad input.
template <typename F>
void expect_clean_failure(F&& parse) {
  try {
    parse();
  } catch (const InputError&) {
  } catch (const std::invalid_argument&) {
  } catch (const std::out_of_range&) {
  } catch (const std::runtime_error&) {
  }
}

}  // namespace canyon::fuzz
