#include "canyon/city/city_model.hpp"

#include <algorithm>

namespace canyon::city {

CityModel::Extent CityModel::extent() const {
  Extent e{1e300, 1e300, -1e300, -1e300};
  for (const auto& b : buildings) {
    for (const auto& p : b.footprint.outer) {
      e.min_x = std::min(e.min_x, p.x);
      e.min_y = std::min(e.min_y, p.y);
      e.max_x = std::max(e.max_x, p.x);
      e.max_y = std::max(e.max_y, p.y);
    }
  }
  return e;
}

}  // namespace canyon::city
