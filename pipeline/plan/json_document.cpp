#include "json_document.hpp"

#include <fstream>

namespace canyon::planner {

nlohmann::json read_json_document(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, what.empty() ? "cannot open" : "cannot open " + what);
  return parse_json_bounded<nlohmann::json>(in, path);
}

}  // namespace canyon::planner
