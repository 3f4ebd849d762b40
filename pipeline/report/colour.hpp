#pragma once
// "#rrggbb" colours of the report (the style classes, planners, constellations) for cairo.

#include <cairo.h>

#include <cstdint>
#include <cstdio>
#include <string>

namespace canyon::report {

// 0xRRGGBB; black for anything that is not "#rrggbb".
inline std::uint32_t rgb_of(const std::string& hex) {
  unsigned v = 0;
  if (hex.size() == 7 && hex[0] == '#' && std::sscanf(hex.c_str() + 1, "%06x", &v) == 1) return v;
  return 0;
}

inline void set_source_colour(cairo_t* cr, const std::string& hex, double alpha = 1.0) {
  const std::uint32_t v = rgb_of(hex);
  cairo_set_source_rgba(cr, ((v >> 16) & 255) / 255.0, ((v >> 8) & 255) / 255.0, (v & 255) / 255.0,
                        alpha);
}

}  // namespace canyon::report
