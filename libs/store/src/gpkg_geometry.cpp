#include "gpkg_geometry.hpp"

#include <bit>
#include <cstdint>

namespace canyon::store {
namespace {
void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void put_f64(std::string& out, double v) {
  const auto bits = std::bit_cast<std::uint64_t>(v);
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((bits >> (8 * i)) & 0xff));
}
}  // namespace

std::string gpkg_rectangle(int srs_id, double x_min, double y_min, double x_max, double y_max) {
  std::string b;
  b += "GP";
  b.push_back(0);     // version 1
  b.push_back(0x03);  // flags: little endian, envelope [minx, maxx, miny, maxy]
  put_u32(b, static_cast<std::uint32_t>(srs_id));
  put_f64(b, x_min);
  put_f64(b, x_max);
  put_f64(b, y_min);
  put_f64(b, y_max);
  b.push_back(1);  // WKB little endian
  put_u32(b, 3);   // Polygon
  put_u32(b, 1);   // one ring
  put_u32(b, 5);   // closed, counter-clockwise
  const double xs[5] = {x_min, x_max, x_max, x_min, x_min};
  const double ys[5] = {y_min, y_min, y_max, y_max, y_min};
  for (int i = 0; i < 5; ++i) {
    put_f64(b, xs[i]);
    put_f64(b, ys[i]);
  }
  return b;
}

}  // namespace canyon::store
