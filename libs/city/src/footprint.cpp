#include "footprint.hpp"

#include <cpl_error.h>
#include <ogr_api.h>

#include <algorithm>
#include <cmath>
#include <memory>

namespace canyon::city::detail {
namespace {

using GeomPtr = std::unique_ptr<OGRGeometry, decltype(&OGRGeometryFactory::destroyGeometry)>;
GeomPtr own(OGRGeometry* g) {
  return GeomPtr(g, &OGRGeometryFactory::destroyGeometry);
}

double signed_area(const Ring& r) {
  double a = 0;
  for (std::size_t i = 0, n = r.size(); i < n; ++i) {
    const auto& p = r[i];
    const auto& q = r[(i + 1) % n];
    a += p.x * q.y - q.x * p.y;
  }
  return 0.5 * a;
}

// Ring without closing vertex or repeated vertices (within 1 mm). Returns false if degenerate.
bool clean_ring(const OGRLinearRing& in, Ring& out, bool& had_duplicates) {
  out.clear();
  for (int i = 0; i < in.getNumPoints(); ++i) {
    const Point2 p{in.getX(i), in.getY(i)};
    if (!out.empty() && std::hypot(p.x - out.back().x, p.y - out.back().y) < 1e-3) {
      if (i != in.getNumPoints() - 1) had_duplicates = true;  // the closing vertex is expected
      continue;
    }
    out.push_back(p);
  }
  while (out.size() > 1 &&
         std::hypot(out.front().x - out.back().x, out.front().y - out.back().y) < 1e-3) {
    out.pop_back();
  }
  return out.size() >= 3 && std::abs(signed_area(out)) > 1e-6;
}

void add_repair(Extracted& out, const std::string& what) {
  if (std::find(out.repairs.begin(), out.repairs.end(), what) == out.repairs.end()) {
    out.repairs.push_back(what);
  }
}

// `report_orientation` is false for footprints derived from solids, whose ground faces point
// down (clockwise seen from above) by construction.
void add_polygon(const OGRPolygon& poly, Extracted& out, bool report_orientation) {
  bool duplicates = false, reoriented = false;
  Footprint fp;
  if (!poly.getExteriorRing() || !clean_ring(*poly.getExteriorRing(), fp.outer, duplicates)) return;
  if (signed_area(fp.outer) < 0) {
    std::reverse(fp.outer.begin(), fp.outer.end());
    reoriented = true;
  }
  for (int k = 0; k < poly.getNumInteriorRings(); ++k) {
    Ring hole;
    if (!clean_ring(*poly.getInteriorRing(k), hole, duplicates)) continue;
    if (signed_area(hole) > 0) {
      std::reverse(hole.begin(), hole.end());
      reoriented = true;
    }
    fp.holes.push_back(std::move(hole));
  }
  if (duplicates) add_repair(out, "duplicate vertices removed");
  if (reoriented && report_orientation) add_repair(out, "ring orientation corrected");
  out.parts.push_back(std::move(fp));
}

void add_polygonal(const OGRGeometry& g, Extracted& out, bool report_orientation) {
  switch (wkbFlatten(g.getGeometryType())) {
    case wkbPolygon:
      add_polygon(*g.toPolygon(), out, report_orientation);
      break;
    case wkbMultiPolygon:
      for (const auto* p : *g.toMultiPolygon()) add_polygon(*p, out, report_orientation);
      break;
    case wkbGeometryCollection:
      for (const auto* p : *g.toGeometryCollection()) add_polygonal(*p, out, report_orientation);
      break;
    default:
      break;  // lines/points left by MakeValid carry no area
  }
}

// Collects polygon patches of a 3D surface geometry.
void collect_patches(const OGRGeometry& g, std::vector<const OGRPolygon*>& patches) {
  const auto type = wkbFlatten(g.getGeometryType());
  if (type == wkbPolygon || type == wkbTriangle) {
    patches.push_back(g.toPolygon());
  } else if (type == wkbPolyhedralSurface || type == wkbTIN) {
    for (const auto* p : *g.toPolyhedralSurface()) patches.push_back(p);
  } else if (OGR_GT_IsSubClassOf(type, wkbGeometryCollection)) {
    for (const auto* p : *g.toGeometryCollection()) collect_patches(*p, patches);
  }
}

// Bounds of one feature, before any expensive work (docs/reliability.md): the largest real
// footprints have a few thousand vertices and a handful of self-crossings when invalid.
constexpr long kMaxVertices = 20000;
constexpr long kMaxCrossings = 64;
constexpr long kMaxPieces = 500;

void rings_of(const OGRGeometry& g, std::vector<const OGRLinearRing*>& rings) {
  switch (wkbFlatten(g.getGeometryType())) {
    case wkbPolygon:
      for (const auto* r : *g.toPolygon()) rings.push_back(r);
      break;
    case wkbMultiPolygon:
    case wkbGeometryCollection:
      for (const auto* p : *g.toGeometryCollection()) rings_of(*p, rings);
      break;
    default:
      break;
  }
}

long vertex_count(const OGRGeometry& g) {
  std::vector<const OGRLinearRing*> rings;
  rings_of(g, rings);
  long n = 0;
  for (const auto* r : rings) n += r->getNumPoints();
  return n;
}

long polygon_count(const OGRGeometry& g) {
  const auto t = wkbFlatten(g.getGeometryType());
  if (t == wkbPolygon) return 1;
  if (t == wkbMultiPolygon || t == wkbGeometryCollection) {
    long n = 0;
    for (const auto* p : *g.toGeometryCollection()) n += polygon_count(*p);
    return n;
  }
  return 0;
}

// Proper crossings between non-adjacent edges of all rings, counted up to `stop` + 1 (pairs of
// edges, brute force over at most kMaxVertices^2 / 2 cheap tests, with a bounding-box reject).
long self_crossings(const OGRGeometry& g, long stop) {
  struct Edge {
    double ax, ay, bx, by;
  };
  std::vector<const OGRLinearRing*> rings;
  rings_of(g, rings);
  std::vector<Edge> edges;
  for (const auto* r : rings)
    for (int i = 0; i + 1 < r->getNumPoints(); ++i)
      edges.push_back({r->getX(i), r->getY(i), r->getX(i + 1), r->getY(i + 1)});
  const auto orient = [](double ax, double ay, double bx, double by, double cx, double cy) {
    const double v = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
    return (v > 0) - (v < 0);
  };
  long n = 0;
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const Edge& e = edges[i];
    for (std::size_t j = i + 2; j < edges.size(); ++j) {
      const Edge& f = edges[j];
      if (std::max(e.ax, e.bx) < std::min(f.ax, f.bx) ||
          std::max(f.ax, f.bx) < std::min(e.ax, e.bx) ||
          std::max(e.ay, e.by) < std::min(f.ay, f.by) ||
          std::max(f.ay, f.by) < std::min(e.ay, e.by))
        continue;
      if (orient(e.ax, e.ay, e.bx, e.by, f.ax, f.ay) * orient(e.ax, e.ay, e.bx, e.by, f.bx, f.by) <
              0 &&
          orient(f.ax, f.ay, f.bx, f.by, e.ax, e.ay) * orient(f.ax, f.ay, f.bx, f.by, e.bx, e.by) <
              0 &&
          ++n > stop)
        return n;
    }
  }
  return n;
}

}  // namespace

bool is_polygonal(OGRwkbGeometryType type) {
  const auto t = wkbFlatten(type);
  return t == wkbPolygon || t == wkbMultiPolygon || t == wkbPolyhedralSurface || t == wkbTIN ||
         t == wkbMultiSurface || t == wkbCurvePolygon || t == wkbTriangle ||
         t == wkbGeometryCollection;
}

namespace {

// Whether every patch is horizontal (a planar footprint set, e.g. a multi-part LoD1 footprint
// with its ground elevation as Z).
bool all_horizontal(const std::vector<const OGRPolygon*>& patches) {
  for (const auto* p : patches) {
    OGREnvelope3D e;
    p->getEnvelope(&e);
    if (e.MaxZ - e.MinZ > 0.01) return false;
  }
  return true;
}

// Whether a solid is one prism: every face vertical, or horizontal at its lowest or highest
// level (an LoD1 block).
bool is_prism(const std::vector<const OGRPolygon*>& patches, double min_z, double max_z) {
  for (const auto* p : patches) {
    OGREnvelope3D e;
    p->getEnvelope(&e);
    const bool horizontal = e.MaxZ - e.MinZ < 0.01;
    if (horizontal && (std::abs(e.MinZ - min_z) < 0.05 || std::abs(e.MaxZ - max_z) < 0.05))
      continue;
    auto flat = own(p->clone());
    flat->flattenTo2D();
    if (!horizontal && flat->toPolygon()->get_Area() < 1e-4) continue;  // a wall
    return false;
  }
  return true;
}

}  // namespace

Extracted extract_footprints(const OGRGeometry& geometry, const ExtractOptions& options) {
  Extracted out;
  OGREnvelope3D env;
  geometry.getEnvelope(&env);
  out.has_z = geometry.Is3D() != 0;
  out.min_z = env.MinZ;
  out.max_z = env.MaxZ;

  GeomPtr flat = own(nullptr);
  const auto type = wkbFlatten(geometry.getGeometryType());
  std::vector<const OGRPolygon*> patches;
  collect_patches(geometry, patches);
  bool planar = type == wkbPolygon || type == wkbCurvePolygon ||
                (type == wkbMultiPolygon && (!out.has_z || all_horizontal(patches)));
  if (!planar && out.has_z && !is_prism(patches, env.MinZ, env.MaxZ)) {
    const Decomposition d = decompose_solid(patches, options.solid_step_m, options.solid_dz_m);
    out.columns = d.columns;
    out.odd_columns = d.odd_columns;
    for (const auto* patch : patches) {
      const OGRLinearRing* ring = patch->getExteriorRing();
      if (!ring || ring->getNumPoints() < 4) continue;
      std::vector<std::array<double, 3>> face;
      for (int k = 0; k + 1 < ring->getNumPoints(); ++k)
        face.push_back({ring->getX(k), ring->getY(k), ring->getZ(k)});
      out.faces.push_back(std::move(face));
    }
    if (out.columns.empty())
      out.rejection = "3D solid with no closed volume (column decomposition)";
    return out;
  }
  out.planar = planar;
  if (planar && out.has_z) {
    for (const auto* patch : patches) {
      const OGRLinearRing* ring = patch->getExteriorRing();
      if (!ring) continue;
      for (int k = 0; k + 1 < ring->getNumPoints(); ++k)
        out.ground_vertices.push_back({ring->getX(k), ring->getY(k), ring->getZ(k)});
    }
  }
  if (planar) {
    flat = own(geometry.clone());
    if (type == wkbCurvePolygon) flat = own(OGRGeometryFactory::forceToPolygon(flat.release()));
    flat->flattenTo2D();
  } else {
    // A prism solid: union the lowest horizontal faces (the ground face); failing that, every
    // face that is not vertical (non-zero projected area).
    OGRMultiPolygon ground, any;
    for (const auto* p : patches) {
      OGREnvelope3D e;
      p->getEnvelope(&e);
      auto copy = own(p->clone());
      copy->flattenTo2D();
      const double area = copy->toPolygon()->get_Area();
      if (area < 1e-4) continue;  // a wall
      if (e.MaxZ - e.MinZ < 0.01 && e.MinZ - env.MinZ < 0.01) {
        ground.addGeometry(copy.get());
      }
      any.addGeometry(copy.get());
    }
    const OGRMultiPolygon& chosen = ground.IsEmpty() ? any : ground;
    if (chosen.IsEmpty()) {
      out.rejection = "3D geometry has no face with a horizontal extent";
      return out;
    }
    flat = own(chosen.UnionCascaded());
    if (!flat) {
      out.rejection = "could not merge the solid's faces into a footprint";
      return out;
    }
  }
  // GEOS reports why a geometry is invalid through GDAL's error handler; the reason is carried
  // in our own report instead of being printed.
  const long vertices = vertex_count(*flat);
  if (vertices > kMaxVertices) {
    out.rejection = std::to_string(vertices) + " vertices, more than " +
                    std::to_string(kMaxVertices) + " (not a building outline)";
    return out;
  }
  CPLPushErrorHandler(CPLQuietErrorHandler);
  const bool valid = flat->IsValid() != 0;
  CPLPopErrorHandler();
  if (!valid) {
    // MakeValid's work grows with the crossings (a random 500-vertex ring: minutes and
    // thousands of pieces): count them first, cheaply, and refuse a tangle.
    const long crossings = self_crossings(*flat, kMaxCrossings);
    if (crossings > kMaxCrossings) {
      out.rejection = "invalid polygon with more than " + std::to_string(kMaxCrossings) +
                      " self-intersections: not repaired (not a building outline)";
      return out;
    }
    auto repaired = own(flat->MakeValid());
    if (!repaired || repaired->IsEmpty()) {
      out.rejection = "invalid polygon (self-intersection) could not be repaired";
      return out;
    }
    add_repair(out, "invalid polygon repaired (self-intersection)");
    flat = std::move(repaired);
  }
  if (polygon_count(*flat) > kMaxPieces) {
    out.rejection = "more than " + std::to_string(kMaxPieces) + " polygons (not a building)";
    return out;
  }
  add_polygonal(*flat, out, planar);
  if (out.parts.empty()) out.rejection = "no polygon with an area";
  return out;
}

}  // namespace canyon::city::detail
