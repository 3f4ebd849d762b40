#pragma once
// Schema migrations compiled in from schemas/store/*.sql (see CMakeLists.txt).
#include <vector>

namespace canyon::store {
struct Migration {
  const char* name;
  const char* sql;
};
// In order: migrations()[k] takes the schema from version k to k + 1.
const std::vector<Migration>& migrations();
}  // namespace canyon::store
