// The only CGAL translation unit of the city library: exact point-to-segment distance
// comparisons for contact points.
#include "canyon/city/contact_points.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>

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
  return spelling(kContactMethods, m).data();  // the table's literals end in NUL
}

ContactMethod contact_method_from_string(const std::string& s) {
  return require_choice(kContactMethods, s, "contact-point method");
}

struct ContactPointIndex::Impl {
  double min_x = 0, min_y = 0, bucket = 16;
  int nx = 0, ny = 0;
  std::size_t standing = 0;
  // Per standing building: the structure it is a part of (the parts of one source feature —
  // a multi-polygon's polygons, a decomposed solid's columns — are one structure, counted once).
  std::vector<int> structure_of;
  std::size_t structures = 0;
  std::vector<Segment> segments;
  std::vector<Corner> corners;
  // Per standing building: its segments segments[seg_begin[b] .. seg_begin[b + 1]) and its
  // footprint's bounding box.
  std::vector<int> seg_begin;
  std::vector<std::array<double, 4>> box;  // x0, y0, x1, y1
  // Per bucket: the buildings whose box overlaps it (walls), and the corners in it.
  std::vector<std::vector<int>> building_buckets, corner_buckets;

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
  std::map<std::tuple<std::string, std::string, long>, int> structure;
  for (const Building& b : model.buildings) {
    if (!(b.base_m <= z && z < b.top_m)) continue;
    // A building without a source feature (built in code) is a structure of its own.
    const auto key = b.feature >= 0 ? std::make_tuple(b.file, b.layer, b.feature)
                                    : std::make_tuple(std::string(), b.id, -1L);
    const auto [it, fresh] = structure.emplace(key, static_cast<int>(structure.size()));
    m.structure_of.push_back(it->second);
    m.seg_begin.push_back(static_cast<int>(m.segments.size()));
    m.box.push_back({1e300, 1e300, -1e300, -1e300});
    const auto add_ring = [&](const Ring& ring) {
      for (std::size_t i = 0; i < ring.size(); ++i) {
        const Point2& a = ring[i];
        const Point2& c = ring[(i + 1) % ring.size()];
        m.segments.push_back({K::Segment_2(K::Point_2(a.x, a.y), K::Point_2(c.x, c.y)), a.x, a.y,
                              c.x, c.y, standing});
        m.corners.push_back({K::Point_2(a.x, a.y), standing});
        x0 = std::min(x0, a.x), y0 = std::min(y0, a.y);
        x1 = std::max(x1, a.x), y1 = std::max(y1, a.y);
        auto& bb = m.box.back();
        bb[0] = std::min(bb[0], a.x), bb[1] = std::min(bb[1], a.y);
        bb[2] = std::max(bb[2], a.x), bb[3] = std::max(bb[3], a.y);
      }
    };
    add_ring(b.footprint.outer);
    for (const Ring& h : b.footprint.holes) add_ring(h);
    ++standing;
  }
  m.standing = static_cast<std::size_t>(standing);
  m.structures = structure.size();
  m.seg_begin.push_back(static_cast<int>(m.segments.size()));
  if (m.segments.empty()) return;
  m.min_x = x0, m.min_y = y0;
  m.nx = std::max(1, static_cast<int>(std::ceil((x1 - x0) / bucket_m)));
  m.ny = std::max(1, static_cast<int>(std::ceil((y1 - y0) / bucket_m)));
  m.building_buckets.resize(static_cast<std::size_t>(m.nx) * static_cast<std::size_t>(m.ny));
  m.corner_buckets.resize(m.building_buckets.size());
  for (std::size_t b = 0; b < m.box.size(); ++b) {
    const auto& bb = m.box[b];
    for (int j = m.by(bb[1]); j <= m.by(bb[3]); ++j)
      for (int i = m.bx(bb[0]); i <= m.bx(bb[2]); ++i)
        m.building_buckets[static_cast<std::size_t>(j * m.nx + i)].push_back(static_cast<int>(b));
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
  // Buildings already decided in this query (found or not), and structures already counted:
  // per-thread stamps.
  thread_local std::vector<unsigned> stamp, counted;
  thread_local unsigned generation = 0;
  if (stamp.size() < m.standing || counted.size() < m.structures) {
    stamp.assign(m.standing, 0), counted.assign(m.structures, 0), generation = 0;
  }
  if (++generation == 0) {
    std::fill(stamp.begin(), stamp.end(), 0), std::fill(counted.begin(), counted.end(), 0);
    generation = 1;
  }
  const auto seen = [&](int b) { return stamp[static_cast<std::size_t>(b)] == generation; };
  int found = 0;
  const auto count_structure_of = [&](int b) {
    const auto s = static_cast<std::size_t>(m.structure_of[static_cast<std::size_t>(b)]);
    if (counted[s] == generation) return;
    counted[s] = generation;
    ++found;
  };
  for (int j = m.by(qy0); j <= m.by(qy1); ++j) {
    for (int i = m.bx(qx0); i <= m.bx(qx1); ++i) {
      const std::size_t cell = static_cast<std::size_t>(j * m.nx + i);
      if (method == ContactMethod::ExactWalls) {
        // Per building (once per query): its box first — farther than r means none of its
        // walls is within r — then its walls until one is.
        for (int b : m.building_buckets[cell]) {
          if (seen(b)) continue;
          stamp[static_cast<std::size_t>(b)] = generation;
          const auto& bb = m.box[static_cast<std::size_t>(b)];
          const double dx = std::max({bb[0] - x, 0.0, x - bb[2]});
          const double dy = std::max({bb[1] - y, 0.0, y - bb[3]});
          const double band = kFilterBand * (1.0 + r2);
          bool hit = false;
          if (dx * dx + dy * dy <= r2 + band) {
            for (int k = m.seg_begin[static_cast<std::size_t>(b)];
                 k < m.seg_begin[static_cast<std::size_t>(b) + 1] && !hit; ++k) {
              const Segment& seg = m.segments[static_cast<std::size_t>(k)];
              const double d2 = squared_distance(seg, x, y);
              hit = d2 < r2 - band   ? true
                    : d2 > r2 + band ? false
                                     : within(p, seg.seg, r2) != CGAL::LARGER;
            }
          }
          if (hit) count_structure_of(b);
        }
      } else {
        for (int c : m.corner_buckets[cell]) {
          const Corner& corner = m.corners[static_cast<std::size_t>(c)];
          if (seen(corner.building)) continue;
          if (within(p, corner.p, r2) != CGAL::LARGER) {
            stamp[static_cast<std::size_t>(corner.building)] = generation;
            count_structure_of(corner.building);
          }
        }
      }
    }
  }
  return found;
}

}  // namespace canyon::city
