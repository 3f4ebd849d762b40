#include "kml_outline.hpp"

#include <ogrsf_frmts.h>

#include <cmath>
#include <cstring>
#include <string>

namespace canyon::city::detail {
namespace {

// Ends of a ring this close (degrees: KML is WGS 84 longitude, latitude; ~1 m) are one
// vertex digitised twice: Google Earth draws such a ring closed (GNSS-RUMS's b7a is one).
constexpr double kCloseTolDeg = 1e-5;

// A closed LineString / LinearRing (first vertex = last, at least a triangle) as a Polygon;
// ends apart by less than kCloseTolDeg are closed and `repairs` says so.
std::unique_ptr<OGRPolygon> ring_polygon(const OGRSimpleCurve& line, std::string& repairs) {
  const int n = line.getNumPoints();
  if (n < 3) return nullptr;
  const double dx = line.getX(0) - line.getX(n - 1), dy = line.getY(0) - line.getY(n - 1);
  const bool closed = dx == 0 && dy == 0;
  if (!closed && (std::abs(dx) > kCloseTolDeg || std::abs(dy) > kCloseTolDeg)) return nullptr;
  if (closed && n < 4) return nullptr;
  auto ring = std::make_unique<OGRLinearRing>();
  for (int k = 0; k < n; ++k) ring->addPoint(line.getX(k), line.getY(k), line.getZ(k));
  if (!closed) {
    ring->addPoint(line.getX(0), line.getY(0), line.getZ(0));
    repairs = "ring closed (its ends were " +
              std::to_string(static_cast<int>(std::hypot(dx, dy) * 111320 * 100 + 0.5)) +
              " cm apart)";
  }
  auto poly = std::make_unique<OGRPolygon>();
  poly->addRingDirectly(ring.release());
  return poly;
}

// Adds the polygons of `g` to `out`; false for a part that is not a closed ring or a polygon.
bool collect(const OGRGeometry& g, OGRMultiPolygon& out, std::string& repairs) {
  switch (wkbFlatten(g.getGeometryType())) {
    case wkbPolygon:
      out.addGeometry(&g);
      return true;
    case wkbLineString:
    case wkbLinearRing: {
      auto poly = ring_polygon(*g.toSimpleCurve(), repairs);
      if (!poly) return false;
      out.addGeometryDirectly(poly.release());
      return true;
    }
    case wkbMultiPolygon:
    case wkbMultiLineString:
    case wkbGeometryCollection: {
      for (const OGRGeometry* part : *g.toGeometryCollection())
        if (!collect(*part, out, repairs)) return false;
      return true;
    }
    default:
      return false;
  }
}

}  // namespace

bool is_kml_driver(const char* name) {
  return name && (std::strcmp(name, "LIBKML") == 0 || std::strcmp(name, "KML") == 0);
}

KmlOutline kml_outline(OGRFeature& feature, int altitude_mode_field, int extrude_field) {
  KmlOutline out;
  const OGRGeometry* g = feature.GetGeometryRef();
  if (!g || g->IsEmpty()) {
    out.rejection = "no geometry";
    return out;
  }
  const std::string mode =
      altitude_mode_field >= 0 && feature.IsFieldSetAndNotNull(altitude_mode_field)
          ? feature.GetFieldAsString(altitude_mode_field)
          : (altitude_mode_field < 0 && g->Is3D() ? "absolute" : "");
  if (mode == "absolute") {
    out.altitude = KmlAltitude::Absolute;
  } else if (mode == "relativeToGround") {
    out.altitude = KmlAltitude::RelativeToGround;
  } else {
    out.rejection = "altitudeMode " +
                    (mode.empty() ? std::string("clampToGround (the default)") : mode) +
                    ": no height (a building needs absolute or relativeToGround)";
    return out;
  }
  if (extrude_field >= 0 && feature.IsFieldSetAndNotNull(extrude_field) &&
      feature.GetFieldAsInteger(extrude_field) != 1) {
    out.rejection = "not extruded (<extrude>1</extrude>): a ring in the air, not a building";
    return out;
  }
  if (!g->Is3D()) {
    out.rejection = "no altitude in the coordinates";
    return out;
  }
  auto polygons = std::make_unique<OGRMultiPolygon>();
  if (!collect(*g, *polygons, out.repairs) || polygons->IsEmpty()) {
    out.rejection = "not a closed ring or polygon";
    return out;
  }
  out.polygons = std::move(polygons);
  return out;
}

}  // namespace canyon::city::detail
