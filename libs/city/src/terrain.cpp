#include "canyon/city/terrain.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace canyon::city {

VerticalReference vertical_reference_from_string(const std::string& name) {
  if (name == "orthometric") return VerticalReference::Orthometric;
  if (name == "ellipsoidal") return VerticalReference::Ellipsoidal;
  throw std::invalid_argument("'" + name + "': expected orthometric or ellipsoidal");
}

const char* to_string(VerticalReference r) {
  return r == VerticalReference::Orthometric ? "orthometric" : "ellipsoidal";
}

const char* to_string(GroundSource s) {
  switch (s) {
    case GroundSource::Dem:
      return "dem";
    case GroundSource::BuildingBases:
      return "building-bases";
    case GroundSource::Flat:
      return "flat";
  }
  return "?";
}

Terrain Terrain::flat(double z, std::string description) {
  Terrain t;
  t.source_ = GroundSource::Flat;
  t.description_ =
      description.empty() ? "no DEM and no ground elevations in the sources" : description;
  t.flat_ = t.min_ = t.max_ = z;
  return t;
}

Terrain terrain_from_grid(GroundSource source, std::string description, double x0, double y0,
                          double step, int nx, int ny, std::vector<float> z, long filled) {
  Terrain t;
  t.source_ = source;
  t.description_ = std::move(description);
  t.x0_ = x0;
  t.y0_ = y0;
  t.step_ = step;
  t.nx_ = nx;
  t.ny_ = ny;
  t.z_ = std::move(z);
  t.filled_ = filled;
  t.finish_stats();
  return t;
}

void Terrain::finish_stats() {
  if (z_.empty()) return;
  const auto [lo, hi] = std::minmax_element(z_.begin(), z_.end());
  min_ = *lo;
  max_ = *hi;
}

double Terrain::at(double x, double y) const {
  if (z_.empty()) return flat_;
  const double fx = std::clamp((x - x0_) / step_, 0.0, static_cast<double>(nx_ - 1));
  const double fy = std::clamp((y - y0_) / step_, 0.0, static_cast<double>(ny_ - 1));
  const int i = std::min(static_cast<int>(fx), nx_ - 2 < 0 ? 0 : nx_ - 2);
  const int j = std::min(static_cast<int>(fy), ny_ - 2 < 0 ? 0 : ny_ - 2);
  const double u = nx_ > 1 ? fx - i : 0, v = ny_ > 1 ? fy - j : 0;
  const auto node = [&](int a, int b) {
    return static_cast<double>(
        z_[static_cast<std::size_t>(std::min(b, ny_ - 1)) * static_cast<std::size_t>(nx_) +
           static_cast<std::size_t>(std::min(a, nx_ - 1))]);
  };
  return (1 - u) * (1 - v) * node(i, j) + u * (1 - v) * node(i + 1, j) +
         (1 - u) * v * node(i, j + 1) + u * v * node(i + 1, j + 1);
}

std::pair<double, double> Terrain::range_over(const Footprint& f) const {
  double lo = 1e300, hi = -1e300, x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const auto& p : f.outer) {
    const double z = at(p.x, p.y);
    lo = std::min(lo, z), hi = std::max(hi, z);
    x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  }
  if (z_.empty() || f.outer.empty()) return {lo, hi};
  // Grid nodes inside the footprint (a hollow under a large roof counts too).
  const int i0 = std::max(0, static_cast<int>(std::ceil((x0 - x0_) / step_)));
  const int i1 = std::min(nx_ - 1, static_cast<int>(std::floor((x1 - x0_) / step_)));
  const int j0 = std::max(0, static_cast<int>(std::ceil((y0 - y0_) / step_)));
  const int j1 = std::min(ny_ - 1, static_cast<int>(std::floor((y1 - y0_) / step_)));
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      const double x = x0_ + i * step_, y = y0_ + j * step_;
      if (!ring_contains(f.outer, x, y)) continue;
      const double z = z_[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) +
                          static_cast<std::size_t>(i)];
      lo = std::min(lo, z), hi = std::max(hi, z);
    }
  }
  return {lo, hi};
}

}  // namespace canyon::city
