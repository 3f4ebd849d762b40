// The only CGAL translation unit of the city library: exact point-to-segment distance
// comparisons for contact points.
#include "canyon/city/contact_points.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace canyon::city {
namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;

struct Segment {
  K::Segment_2 seg;
  double ax, ay, bx, by;  // the same, as doubles for the floating-point filter
  int building;           // index among the standing buildings
};

// Squared distance from (x, y) to the segment, in double precision.
double squared_distance(const Segment& s, double x, double y) {
  const double dx = s.bx - s.ax, dy = s.by - s.ay;
  const double px = x - s.ax, py = y - s.ay;
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? (px * dx + py * dy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double ex = px - t * dx, ey = py - t * dy;
  return ex * ex + ey * ey;
}

// Whether a double-precision squared distance d2 decides "d2 <= r2" for sure: its rounding
// error is far below 1e-6 m^2 for map coordinates (differences of UTM coordinates are exact to
// ~1e-9 m), so only distances within that band of the radius go to CGAL's exact predicate.
constexpr double kFilterBand = 1e-6;
struct Corner {
  K::Point_2 p;
  int building;
};
}  // namespace

const char* to_string(ContactMethod m) {
  return m == ContactMethod::ExactWalls ? "exact" : "corners";
}

ContactMethod contact_method_from_string(const std::string& s) {
  if (s == "exact") return ContactMethod::ExactWalls;
  if (s == "corners") return ContactMethod::SampledCorners;
  throw std::invalid_argument("unknown contact-point method '" + s +
                              "' (expected exact or corners)");
}

struct ContactPointIndex::Impl {
  double min_x = 0, min_y = 0, bucket = 16;
  int nx = 0, ny = 0;
  std::size_t standing = 0;
  std::vector<Segment> segments;
  std::vector<Corner> corners;
  // Per bucket: indices into segments / corners. A segment is listed in every bucket its
  // bounding box overlaps.
  std::vector<std::vector<int>> seg_buckets, corner_buckets;

  int bx(double x) const {
    return std::clamp(static_cast<int>(std::floor((x - min_x) / bucket)), 0, nx - 1);
  }
  int by(double y) const {
    return std::clamp(static_cast<int>(std::floor((y - min_y) / bucket)), 0, ny - 1);
  }
};

ContactPointIndex::ContactPointIndex(const CityModel& model, double z, double bucket_m)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.bucket = bucket_m;
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  int standing = 0;
  for (const Building& b : model.buildings) {
    if (!(b.base_m <= z && z < b.top_m)) continue;
    const auto add_ring = [&](const Ring& ring) {
      for (std::size_t i = 0; i < ring.size(); ++i) {
        const Point2& a = ring[i];
        const Point2& c = ring[(i + 1) % ring.size()];
        m.segments.push_back({K::Segment_2(K::Point_2(a.x, a.y), K::Point_2(c.x, c.y)), a.x, a.y,
                              c.x, c.y, standing});
        m.corners.push_back({K::Point_2(a.x, a.y), standing});
        x0 = std::min(x0, a.x), y0 = std::min(y0, a.y);
        x1 = std::max(x1, a.x), y1 = std::max(y1, a.y);
      }
    };
    add_ring(b.footprint.outer);
    for (const Ring& h : b.footprint.holes) add_ring(h);
    ++standing;
  }
  m.standing = static_cast<std::size_t>(standing);
  if (m.segments.empty()) return;
  m.min_x = x0, m.min_y = y0;
  m.nx = std::max(1, static_cast<int>(std::ceil((x1 - x0) / bucket_m)));
  m.ny = std::max(1, static_cast<int>(std::ceil((y1 - y0) / bucket_m)));
  m.seg_buckets.resize(static_cast<std::size_t>(m.nx) * static_cast<std::size_t>(m.ny));
  m.corner_buckets.resize(m.seg_buckets.size());
  for (std::size_t s = 0; s < m.segments.size(); ++s) {
    const auto bb = m.segments[s].seg.bbox();
    for (int j = m.by(bb.ymin()); j <= m.by(bb.ymax()); ++j)
      for (int i = m.bx(bb.xmin()); i <= m.bx(bb.xmax()); ++i)
        m.seg_buckets[static_cast<std::size_t>(j * m.nx + i)].push_back(static_cast<int>(s));
  }
  for (std::size_t c = 0; c < m.corners.size(); ++c) {
    const auto& p = m.corners[c].p;
    m.corner_buckets[static_cast<std::size_t>(m.by(p.y()) * m.nx + m.bx(p.x()))].push_back(
        static_cast<int>(c));
  }
}

ContactPointIndex::~ContactPointIndex() = default;
ContactPointIndex::ContactPointIndex(ContactPointIndex&&) noexcept = default;

std::size_t ContactPointIndex::buildings() const {
  return impl_->standing;
}

int ContactPointIndex::count(double x, double y, double r, ContactMethod method) const {
  const Impl& m = *impl_;
  if (!(r >= 0) || m.segments.empty()) return 0;
  // Buckets overlapping the query square; skip the query when it misses the index entirely.
  const double qx0 = x - r, qx1 = x + r, qy0 = y - r, qy1 = y + r;
  const double ix1 = m.min_x + m.nx * m.bucket, iy1 = m.min_y + m.ny * m.bucket;
  if (qx1 < m.min_x || qx0 > ix1 || qy1 < m.min_y || qy0 > iy1) return 0;
  const K::Point_2 p(x, y);
  const K::FT r2 = r * r;
  const auto within = K().compare_squared_distance_2_object();
  // Distinct buildings found so far: few per cell, so a small linear list beats a hash set.
  thread_local std::vector<int> found;
  found.clear();
  const auto seen = [&](int b) { return std::find(found.begin(), found.end(), b) != found.end(); };
  for (int j = m.by(qy0); j <= m.by(qy1); ++j) {
    for (int i = m.bx(qx0); i <= m.bx(qx1); ++i) {
      const std::size_t cell = static_cast<std::size_t>(j * m.nx + i);
      if (method == ContactMethod::ExactWalls) {
        for (int s : m.seg_buckets[cell]) {
          const Segment& seg = m.segments[static_cast<std::size_t>(s)];
          if (seen(seg.building)) continue;
          const double d2 = squared_distance(seg, x, y);
          const double band = kFilterBand * (1.0 + r2);
          const bool hit = d2 < r2 - band   ? true
                           : d2 > r2 + band ? false
                                            : within(p, seg.seg, r2) != CGAL::LARGER;
          if (hit) found.push_back(seg.building);
        }
      } else {
        for (int c : m.corner_buckets[cell]) {
          const Corner& corner = m.corners[static_cast<std::size_t>(c)];
          if (seen(corner.building)) continue;
          if (within(p, corner.p, r2) != CGAL::LARGER) found.push_back(corner.building);
        }
      }
    }
  }
  return static_cast<int>(found.size());
}

}  // namespace canyon::city
