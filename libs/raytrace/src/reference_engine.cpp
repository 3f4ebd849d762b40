// Reference engine: obviously correct rather than fast. The LoD1 model is triangulated (walls:
// two triangles each; roofs and raised bottoms: constrained Delaunay triangulation of the
// footprint with holes) into a CGAL AABB tree with exact predicates (EPICK). Reflection
// candidates are every wall whose face comes within reach of the receiver; the mirror point and
// the reflection point are CGAL constructions, independent of the fast engine's arithmetic.
// Columns of decomposed LoD2 solids (CityModel::solids) block as the solid's original faces
// (each face triangulated in its own plane by a constrained Delaunay triangulation), so that
// comparing the engines measures the decomposition; their walls stay the reflectors.
// The terrain that may occlude (terrain_occluders.hpp) is the terrain grid itself, two
// triangles per grid cell through its nodes, blocking but not reflecting.
// This is the only translation unit of libs/raytrace that includes CGAL (compile time on 2
// cores).
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <list>
#include <optional>

#include "canyon/raytrace/engine.hpp"

namespace canyon::raytrace {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = K::Point_3;
using Segment3 = K::Segment_3;
using Triangle3 = K::Triangle_3;
using Polygon2 = CGAL::Polygon_2<K>;
using Plane3 = K::Plane_3;
using TriangleIt = std::vector<Triangle3>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<K, TriangleIt>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

// CDT with a nesting level per face to tell the polygon's inside from its holes.
struct FaceInfo {
  int nesting = -1;
  bool inside() const { return nesting % 2 == 1; }
};
using Vb = CGAL::Triangulation_vertex_base_2<K>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;

void mark_domains(Cdt& cdt) {
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info().nesting = -1;
  std::list<Cdt::Edge> border;
  auto flood = [&](Cdt::Face_handle start, int level) {
    std::list<Cdt::Face_handle> queue{start};
    while (!queue.empty()) {
      auto fh = queue.front();
      queue.pop_front();
      if (fh->info().nesting != -1) continue;
      fh->info().nesting = level;
      for (int i = 0; i < 3; ++i) {
        auto n = fh->neighbor(i);
        if (n->info().nesting != -1) continue;
        if (cdt.is_constrained(Cdt::Edge(fh, i))) {
          border.push_back(Cdt::Edge(fh, i));
        } else {
          queue.push_back(n);
        }
      }
    }
  };
  flood(cdt.infinite_face(), 0);
  while (!border.empty()) {
    auto e = border.front();
    border.pop_front();
    auto n = e.first->neighbor(e.second);
    if (n->info().nesting == -1) flood(n, e.first->info().nesting + 1);
  }
}

class ReferenceEngine final : public Engine {
 public:
  explicit ReferenceEngine(const Scene& scene) : scene_(scene) {
    const double ground = scene.model().ground_elevation_m;
    const auto& buildings = scene.model().buildings;
    const auto& solids = *scene.model().solids;
    // Whether prism p is a column of a solid whose faces are traced instead.
    const auto column = [&](int p) {
      const int s =
          buildings[static_cast<std::size_t>(scene.prisms()[static_cast<std::size_t>(p)].building)]
              .solid;
      return s >= 0 && static_cast<std::size_t>(s) < solids.size();
    };
    std::vector<char> solid_added(solids.size(), 0);
    for (std::size_t p = 0; p < static_cast<std::size_t>(scene.building_prisms()); ++p) {
      const Prism& pr = scene.prisms()[p];
      if (column(static_cast<int>(p))) {
        const auto s =
            static_cast<std::size_t>(buildings[static_cast<std::size_t>(pr.building)].solid);
        if (!solid_added[s]) add_solid(solids[s], static_cast<int>(p));
        solid_added[s] = 1;
      }
      Cdt cdt;
      for (const auto& ring : pr.rings) {
        for (std::size_t k = 0; k < ring.size(); ++k) {
          const auto& a = ring[k];
          const auto& b = ring[(k + 1) % ring.size()];
          cdt.insert_constraint(K::Point_2(a.x(), a.y()), K::Point_2(b.x(), b.y()));
        }
      }
      mark_domains(cdt);
      std::vector<Polygon2> rings;
      for (const auto& ring : pr.rings) {
        Polygon2 poly;
        for (const auto& v : ring) poly.push_back(K::Point_2(v.x(), v.y()));
        rings.push_back(std::move(poly));
      }
      footprints_.push_back(std::move(rings));
      if (column(static_cast<int>(p))) continue;
      for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
        if (!f->info().inside()) continue;
        auto lift = [&](int i, double z) {
          const auto& q = f->vertex(i)->point();
          return Point3(q.x(), q.y(), z);
        };
        add(Triangle3(lift(0, pr.top), lift(1, pr.top), lift(2, pr.top)), static_cast<int>(p));
        if (pr.base > ground + 1e-6) {
          add(Triangle3(lift(0, pr.base), lift(1, pr.base), lift(2, pr.base)), static_cast<int>(p));
        }
      }
    }
    for (std::size_t w = 0; w < scene.walls().size(); ++w) {
      const Wall& wall = scene.walls()[w];
      const Point3 a0(wall.a.x(), wall.a.y(), wall.base), b0(wall.b.x(), wall.b.y(), wall.base);
      const Point3 a1(wall.a.x(), wall.a.y(), wall.top), b1(wall.b.x(), wall.b.y(), wall.top);
      wall_triangles_.push_back({Triangle3(a0, b0, b1), Triangle3(a0, b1, a1)});
      if (!column(wall.prism)) {
        add(Triangle3(a0, b0, b1), wall.prism);
        add(Triangle3(a0, b1, a1), wall.prism);
      }
      // Oriented so that the positive side is the outward side: normal = (b-a) x up.
      wall_planes_.emplace_back(a0, b0, a1);
    }
    add_terrain(scene.terrain());
    tree_.insert(triangles_.begin(), triangles_.end());
    tree_.build();
    tree_.accelerate_distance_queries();
  }

  const char* name() const override { return "reference"; }

  TraceResult trace(const Vec3& rv, const Vec3& sv) const override {
    TraceResult out;
    const Point3 r(rv.x(), rv.y(), rv.z()), s(sv.x(), sv.y(), sv.z());
    if (inside(r)) {
      out.receiver_inside = true;
      out.cls = SignalClass::BLOCKED;
      return out;
    }
    if (auto hit = tree_.any_intersected_primitive(Segment3(r, s))) {
      out.blocked_by = prism_of_[static_cast<std::size_t>(*hit - triangles_.begin())];
    }
    // Every wall within reach: a reflection point rises from R at the satellite's elevation,
    // so it is at most (wall top - z) / tan(el) away horizontally.
    const Vec3 d = (sv - rv).normalized();
    const double tan_el = d.z() / std::max(std::hypot(d.x(), d.y()), 1e-12);
    const double inv_tan = tan_el > 0 ? 1.0 / tan_el : 1e7;
    struct Found {
      double extra;
      int wall;
      Point3 p;
    };
    std::vector<Found> found;
    const auto& walls = scene_.walls();
    for (std::size_t w = 0; w < walls.size(); ++w) {
      const Wall& wall = walls[w];
      if (wall.top < rv.z()) continue;  // the reflection point would be below the receiver
      // Necessary condition (no approximation): P is within (top - z) / tan(el) horizontally.
      const double reach = (wall.top - rv.z()) * inv_tan + 1.0;
      const double dx = std::max({0.0, std::min(wall.a.x(), wall.b.x()) - rv.x(),
                                  rv.x() - std::max(wall.a.x(), wall.b.x())});
      const double dy = std::max({0.0, std::min(wall.a.y(), wall.b.y()) - rv.y(),
                                  rv.y() - std::max(wall.a.y(), wall.b.y())});
      if (dx * dx + dy * dy > reach * reach) continue;
      const Plane3& plane = wall_planes_[w];
      if (plane.oriented_side(r) != CGAL::ON_POSITIVE_SIDE) continue;
      if (plane.oriented_side(s) != CGAL::ON_POSITIVE_SIDE) continue;
      const Point3 foot = plane.projection(s);
      const Point3 mirrored = foot + (foot - s);
      const Segment3 path(r, mirrored);
      std::optional<Point3> p;
      for (std::size_t t = 0; t < 2 && !p; ++t) {
        const auto& tri = wall_triangles_[w][t];
        if (auto x = CGAL::intersection(path, tri)) {
          if (const Point3* q = boost::get<Point3>(&*x)) p = *q;
        }
      }
      if (!p) continue;
      const double extra =
          std::sqrt(CGAL::squared_distance(r, mirrored)) - std::sqrt(CGAL::squared_distance(r, s));
      found.push_back({extra, static_cast<int>(w), *p});
    }
    std::sort(found.begin(), found.end(),
              [](const Found& a, const Found& b) { return a.extra < b.extra; });
    for (const Found& f : found) {
      if (leg_blocked(r, f.p, /*shrink_end=*/true) || leg_blocked(f.p, s, /*shrink_end=*/false)) {
        continue;
      }
      out.reflection = Reflection{f.wall, Vec3(f.p.x(), f.p.y(), f.p.z()), f.extra};
      break;
    }
    const bool direct = out.blocked_by == -1;
    out.cls = direct ? (out.reflection ? SignalClass::MULTIPATH : SignalClass::LOS)
                     : (out.reflection ? SignalClass::NLOS : SignalClass::BLOCKED);
    return out;
  }

 private:
  void add(const Triangle3& t, int prism) {
    if (t.is_degenerate()) return;
    triangles_.push_back(t);
    prism_of_.push_back(prism);
  }

  // A solid's faces, each triangulated in its plane (projected along its normal's largest
  // component, constrained Delaunay on the outline, triangles inside it lifted back onto the
  // plane), blocking as `prism` (one of its columns).
  void add_solid(const city::SolidFaces& solid, int prism) {
    for (const auto& face : solid.faces) {
      if (face.size() < 3) continue;
      // Newell's normal.
      double n[3] = {0, 0, 0};
      for (std::size_t k = 0; k < face.size(); ++k) {
        const auto& a = face[k];
        const auto& b = face[(k + 1) % face.size()];
        n[0] += (a[1] - b[1]) * (a[2] + b[2]);
        n[1] += (a[2] - b[2]) * (a[0] + b[0]);
        n[2] += (a[0] - b[0]) * (a[1] + b[1]);
      }
      const int drop = std::abs(n[0]) > std::abs(n[1]) ? (std::abs(n[0]) > std::abs(n[2]) ? 0 : 2)
                                                       : (std::abs(n[1]) > std::abs(n[2]) ? 1 : 2);
      if (std::abs(n[drop]) < 1e-12) continue;  // degenerate
      const int u = (drop + 1) % 3, v = (drop + 2) % 3;
      const double d = n[0] * face[0][0] + n[1] * face[0][1] + n[2] * face[0][2];
      const auto lift = [&](const K::Point_2& q) {
        double p3[3];
        p3[u] = q.x(), p3[v] = q.y();
        p3[drop] = (d - n[u] * p3[u] - n[v] * p3[v]) / n[drop];
        return Point3(p3[0], p3[1], p3[2]);
      };
      if (face.size() == 3) {
        add(Triangle3(Point3(face[0][0], face[0][1], face[0][2]),
                      Point3(face[1][0], face[1][1], face[1][2]),
                      Point3(face[2][0], face[2][1], face[2][2])),
            prism);
        continue;
      }
      Cdt cdt;
      for (std::size_t k = 0; k < face.size(); ++k) {
        const auto& a = face[k];
        const auto& b = face[(k + 1) % face.size()];
        const K::Point_2 pa(a[u], a[v]), pb(b[u], b[v]);
        if (pa != pb) cdt.insert_constraint(pa, pb);
      }
      mark_domains(cdt);
      for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
        if (!f->info().inside()) continue;
        add(Triangle3(lift(f->vertex(0)->point()), lift(f->vertex(1)->point()),
                      lift(f->vertex(2)->point())),
            prism);
      }
    }
  }

  // Each terrain grid cell that may rise above a receiver's line of sight: two triangles.
  void add_terrain(const TerrainOccluders& occluders) {
    if (occluders.empty()) return;
    const city::Terrain& t = *occluders.terrain();
    const double step = t.step();
    for (int j = 0; j + 1 < t.ny(); ++j) {
      for (int i = 0; i + 1 < t.nx(); ++i) {
        const double z00 = t.node(i, j), z10 = t.node(i + 1, j), z01 = t.node(i, j + 1),
                     z11 = t.node(i + 1, j + 1);
        if (!occluders.may_block(i, j, std::max({z00, z10, z01, z11}))) continue;
        const double x = t.grid_x0() + i * step, y = t.grid_y0() + j * step;
        const Point3 p00(x, y, z00), p10(x + step, y, z10), p01(x, y + step, z01),
            p11(x + step, y + step, z11);
        add(Triangle3(p00, p10, p11), TraceResult::kTerrain);
        add(Triangle3(p00, p11, p01), TraceResult::kTerrain);
      }
    }
  }

  // The leg stops 1 mm short of the reflection point (same convention as the fast engine).
  bool leg_blocked(const Point3& from, const Point3& to, bool shrink_end) const {
    const K::Vector_3 v = to - from;
    const double len = std::sqrt(v.squared_length());
    const K::Vector_3 step = v * (1e-3 / len);
    const Segment3 leg = shrink_end ? Segment3(from, to - step) : Segment3(from + step, to);
    return tree_.do_intersect(leg);
  }

  // Closed prism membership with CGAL's exact bounded-side predicate on each ring.
  bool inside(const Point3& r) const {
    const K::Point_2 q(r.x(), r.y());
    for (std::size_t p = 0; p < footprints_.size(); ++p) {  // the buildings' prisms
      const Prism& pr = scene_.prisms()[p];
      if (r.z() < pr.base || r.z() > pr.top) continue;
      if (r.x() < pr.min.x() || r.x() > pr.max.x() || r.y() < pr.min.y() || r.y() > pr.max.y())
        continue;
      const auto& rings = footprints_[p];
      if (rings[0].bounded_side(q) == CGAL::ON_UNBOUNDED_SIDE) continue;
      bool in_hole = false;
      for (std::size_t h = 1; h < rings.size() && !in_hole; ++h) {
        in_hole = rings[h].bounded_side(q) == CGAL::ON_BOUNDED_SIDE;
      }
      if (!in_hole) return true;
    }
    return false;
  }

  const Scene& scene_;
  std::vector<Triangle3> triangles_;
  std::vector<int> prism_of_;
  std::vector<std::array<Triangle3, 2>> wall_triangles_;  // per wall, for the reflection point
  std::vector<Plane3> wall_planes_;
  std::vector<std::vector<Polygon2>> footprints_;  // per prism: outer ring, then holes
  Tree tree_;
};

}  // namespace

std::unique_ptr<Engine> make_reference_engine(const Scene& scene) {
  return std::make_unique<ReferenceEngine>(scene);
}

}  // namespace canyon::raytrace
