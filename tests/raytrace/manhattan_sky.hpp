#pragma once
// The sky over the shared Manhattan model for the ray-tracing tests: every satellite above 5 deg
// at `iso` on 2026-04-27 (the shared multi-GNSS broadcast file, read once), in `frame`.

#include <string>
#include <vector>

#include "canyon/gnss/nav_file.hpp"
#include "canyon/gnss/sky.hpp"
#include "canyon/raytrace/scene_frame.hpp"
#include "test_data.hpp"

namespace canyon::test {

inline std::vector<raytrace::Vec3> manhattan_satellites(const raytrace::SceneFrame& frame,
                                                        const std::string& iso) {
  static const gnss::NavigationSet nav = [] {
    gnss::NavigationSet n;
    gnss::load_nav_file(n, shared("gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz"),
                        geo::parse_iso8601("2026-04-27T12:00:00Z"));
    n.finalize();
    return n;
  }();
  gnss::SkyQuery q;
  q.time = geo::parse_iso8601(iso);
  q.observer = frame.origin_geodetic();
  q.mask_deg = 5;
  std::vector<raytrace::Vec3> out;
  for (const auto& s : gnss::compute_sky(nav, q).satellites) {
    out.push_back(frame.from_ecef(s.state.position));
  }
  return out;
}

}  // namespace canyon::test
