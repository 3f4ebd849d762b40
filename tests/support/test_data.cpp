#include "test_data.hpp"

#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

namespace canyon::test {

std::string shared(const std::string& relative) {
  const std::filesystem::path p = std::filesystem::path(CANYON_SHARED_DATASETS) / relative;
  if (!std::filesystem::exists(p)) {
    throw std::runtime_error("shared dataset missing: " + p.string() +
                             " (expected ../shared beside the checkout)");
  }
  return p.string();
}

ScratchDir::ScratchDir() {
  std::random_device rd;
  path_ = std::filesystem::temp_directory_path() / ("canyon-test-" + std::to_string(rd()));
  std::filesystem::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::string ScratchDir::write(const std::string& name, const std::string& content) const {
  const std::string p = file(name);
  std::ofstream out(p, std::ios::binary);
  out << content;
  return p;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace canyon::test
