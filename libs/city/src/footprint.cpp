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

}  // namespace

bool is_polygonal(OGRwkbGeometryType type) {
  const auto t = wkbFlatten(type);
  return t == wkbPolygon || t == wkbMultiPolygon || t == wkbPolyhedralSurface || t == wkbTIN ||
         t == wkbMultiSurface || t == wkbCurvePolygon || t == wkbTriangle ||
         t == wkbGeometryCollection;
}

Extracted extract_footprints(const OGRGeometry& geometry) {
  Extracted out;
  OGREnvelope3D env;
  geometry.getEnvelope(&env);
  out.has_z = geometry.Is3D() != 0;
  out.min_z = env.MinZ;
  out.max_z = env.MaxZ;

  GeomPtr flat = own(nullptr);
  const auto type = wkbFlatten(geometry.getGeometryType());
  const bool planar = type == wkbPolygon || type == wkbMultiPolygon || type == wkbCurvePolygon;
  if (planar) {
    flat = own(geometry.clone());
    if (type == wkbCurvePolygon) flat = own(OGRGeometryFactory::forceToPolygon(flat.release()));
    flat->flattenTo2D();
  } else {
    // A solid: union the lowest horizontal faces (the ground face); failing that, every face
    // that is not vertical (non-zero projected area).
    std::vector<const OGRPolygon*> patches;
    collect_patches(geometry, patches);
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
  CPLPushErrorHandler(CPLQuietErrorHandler);
  const bool valid = flat->IsValid() != 0;
  CPLPopErrorHandler();
  if (!valid) {
    auto repaired = own(flat->MakeValid());
    if (!repaired || repaired->IsEmpty()) {
      out.rejection = "invalid polygon (self-intersection) could not be repaired";
      return out;
    }
    add_repair(out, "invalid polygon repaired (self-intersection)");
    flat = std::move(repaired);
  }
  add_polygonal(*flat, out, planar);
  if (out.parts.empty()) out.rejection = "no polygon with an area";
  return out;
}

}  // namespace canyon::city::detail
