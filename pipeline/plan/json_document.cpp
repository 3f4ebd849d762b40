#include "json_document.hpp"

#include <fstream>

#include "canyon/core/error.hpp"

namespace canyon::planner {

nlohmann::json read_json_document(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, what.empty() ? "cannot open" : "cannot open " + what);
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path, 0, std::string("not JSON: ") + e.what());
  }
}

}  // namespace canyon::planner
