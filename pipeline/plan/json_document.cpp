#include "json_document.hpp"

#include <fstream>

#include "canyon/core/error.hpp"

namespace canyon::planner {

nlohmann::json read_json_document(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, what.empty() ? "cannot open" : "cannot open " + what);
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    // parse_error, and out_of_range for a number too large for a double (found by fuzzing:
    // "6666666666666666e66666666666" escaped every reader as an unhandled exception).
    throw InputError(path, 0, std::string("not JSON: ") + e.what());
  }
}

}  // namespace canyon::planner
