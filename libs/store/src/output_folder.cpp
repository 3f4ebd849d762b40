#include "canyon/store/output_folder.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "canyon/store/durable_file.hpp"

namespace canyon::store {
namespace {
namespace fs = std::filesystem;

std::string marker_of(const fs::path& dir) {
  std::ifstream in(dir / kOutputMarker);
  std::ostringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

// Canyon's own housekeeping in a folder: a file being written (".canyon-part.NAME", the marker's
// among them) or a lock (".canyon-NAME.lock"). A folder holding only these is one another
// canyon has just begun: as good as empty.
bool housekeeping(const fs::path& entry) {
  const std::string name = entry.filename().string();
  return name.rfind(".canyon-part.", 0) == 0 ||
         (name.rfind(".canyon-", 0) == 0 && name.ends_with(".lock"));
}

}  // namespace

void check_output_folder(const std::string& dir, const std::string& command,
                         const std::vector<std::string>& signature) {
  std::error_code ec;
  const fs::path p(dir);
  if (!fs::exists(p, ec)) return;
  if (!fs::is_directory(p, ec)) throw std::runtime_error(dir + ": not a folder");
  bool empty = true;
  for (const auto& entry : fs::directory_iterator(p, ec))
    empty = empty && housekeeping(entry.path());
  if (empty) return;
  if (fs::exists(p / kOutputMarker, ec)) {
    const std::string owner = marker_of(p);
    if (owner == command) return;
    throw std::runtime_error(dir + ": written by 'canyon " + owner + "', not by 'canyon " +
                             command + "': give a new or empty folder");
  }
  for (const auto& name : signature)
    if (fs::is_regular_file(p / name, ec)) return;  // an output of an older canyon
  throw std::runtime_error(dir + ": not empty and not an output folder of 'canyon " + command +
                           "': refusing to write into it; give a new or empty folder");
}

void mark_output_folder(const std::string& dir, const std::string& command) {
  fs::create_directories(dir);
  const fs::path marker = fs::path(dir) / kOutputMarker;
  std::error_code ec;
  if (fs::exists(marker, ec) && marker_of(fs::path(dir)) == command) return;
  write_file_durably(marker.string(), command + "\n");
}

void check_outputs_spare_inputs(const std::vector<std::string>& outputs,
                                const std::vector<std::string>& inputs) {
  for (const auto& out : outputs) {
    std::error_code ec;
    if (!fs::exists(out, ec)) continue;
    for (const auto& in : inputs) {
      if (in.empty() || !fs::exists(in, ec)) continue;
      if (fs::equivalent(out, in, ec))
        throw std::runtime_error(out + ": is an input of this run (" + in +
                                 "): writing the outputs would replace it; give another --out");
    }
  }
}

}  // namespace canyon::store
