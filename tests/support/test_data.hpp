#pragma once
// Locations of test inputs. Shared datasets live beside the checkout (../shared/datasets);
// scratch files go to a per-test temporary directory that is removed afterwards.

#include <filesystem>
#include <string>

namespace canyon::test {

// Absolute path of a file under the shared datasets directory, e.g. shared("gnss/igs15904.sp3").
std::string shared(const std::string& relative);

// A fresh temporary directory, removed when the object goes out of scope.
class ScratchDir {
 public:
  ScratchDir();
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  // Writes `content` to a new file and returns its path.
  std::string write(const std::string& name, const std::string& content) const;

 private:
  std::filesystem::path path_;
};

// Whole file content (no decompression).
std::string read_text(const std::string& path);

}  // namespace canyon::test
