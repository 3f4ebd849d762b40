#include "solid_columns.hpp"

#include <gdal_alg.h>
#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

namespace canyon::city::detail {
namespace {

constexpr double kOpenSlabM = 1.0;

struct Tri {
  double x[3], y[3], z[3];
};

// Fan triangles of each face's outer ring (faces of city models are triangles and convex quads).
std::vector<Tri> triangles_of(const std::vector<const OGRPolygon*>& faces) {
  std::vector<Tri> out;
  for (const OGRPolygon* f : faces) {
    const OGRLinearRing* r = f->getExteriorRing();
    if (!r || r->getNumPoints() < 4) continue;
    const int n = r->getNumPoints() - 1;  // closed ring
    for (int k = 1; k + 1 < n; ++k) {
      Tri t;
      const int idx[3] = {0, k, k + 1};
      for (int m = 0; m < 3; ++m) {
        t.x[m] = r->getX(idx[m]);
        t.y[m] = r->getY(idx[m]);
        t.z[m] = r->getZ(idx[m]);
      }
      const double area2 =
          (t.x[1] - t.x[0]) * (t.y[2] - t.y[0]) - (t.x[2] - t.x[0]) * (t.y[1] - t.y[0]);
      if (std::abs(area2) > 1e-9) out.push_back(t);  // vertical faces cross no vertical line
    }
  }
  return out;
}

// A ring of pixel corners from polygonize, in model coordinates, cleaned.
bool to_ring(const OGRLinearRing& r, Ring& out) {
  out.clear();
  for (int i = 0; i + 1 < r.getNumPoints(); ++i) out.push_back({r.getX(i), r.getY(i)});
  return out.size() >= 3;
}

double signed_area(const Ring& r) {
  double a = 0;
  for (std::size_t i = 0, n = r.size(); i < n; ++i)
    a += r[i].x * r[(i + 1) % n].y - r[(i + 1) % n].x * r[i].y;
  return 0.5 * a;
}

// Vertical faces cross no vertical line, so the pairing above sees only the volumes they
// bound. A vertical face that bounds nothing (a noise barrier on a viaduct, a parapet, a pier
// modelled as one face) would vanish: where no column within one step already covers its
// z-range (to dz), the columns it passes through get the face's z-extent over their width.
void add_free_vertical_faces(const std::vector<const OGRPolygon*>& faces, double x0, double y1,
                             double step, int nx, int ny, double dz,
                             std::vector<std::vector<std::pair<double, double>>>& inside,
                             std::vector<char>& open) {
  const auto covered = [&](int i, int j, double lo, double hi) {
    for (int b = std::max(0, j - 1); b <= std::min(ny - 1, j + 1); ++b)
      for (int a = std::max(0, i - 1); a <= std::min(nx - 1, i + 1); ++a)
        for (const auto& iv : inside[static_cast<std::size_t>(b) * nx + a])
          if (iv.first <= lo + dz && iv.second >= hi - dz) return true;
    return false;
  };
  struct Add {
    std::size_t cell;
    double lo, hi;
  };
  std::vector<Add> adds;  // applied after all faces are checked against the paired volumes
  for (const OGRPolygon* f : faces) {
    const OGRLinearRing* r = f->getExteriorRing();
    if (!r || r->getNumPoints() < 4) continue;
    const int n = r->getNumPoints() - 1;
    double area2 = 0;
    for (int k = 0; k < n; ++k) area2 += r->getX(k) * r->getY(k + 1) - r->getX(k + 1) * r->getY(k);
    // The face's horizontal extent: its two farthest-apart vertices in plan.
    int ia = 0, ib = 0;
    double far = 0;
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b) {
        const double d = std::hypot(r->getX(a) - r->getX(b), r->getY(a) - r->getY(b));
        if (d > far) far = d, ia = a, ib = b;
      }
    if (far < 1e-6 || std::abs(area2) > 1e-3 * far) continue;  // not vertical
    const double ax = r->getX(ia), ay = r->getY(ia);
    const double ux = (r->getX(ib) - ax) / far, uy = (r->getY(ib) - ay) / far;
    // The face in (t, z): t along the plan segment.
    std::vector<double> t(static_cast<std::size_t>(n)), z(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
      t[static_cast<std::size_t>(k)] = (r->getX(k) - ax) * ux + (r->getY(k) - ay) * uy;
      z[static_cast<std::size_t>(k)] = r->getZ(k);
    }
    // z-extent of the face over t in [t0, t1]: vertices inside and edge crossings of t0, t1.
    const auto extent = [&](double t0, double t1, double& lo, double& hi) {
      lo = 1e300, hi = -1e300;
      for (int k = 0; k < n; ++k) {
        const std::size_t a = static_cast<std::size_t>(k),
                          b = static_cast<std::size_t>((k + 1) % n);
        if (t[a] >= t0 && t[a] <= t1) lo = std::min(lo, z[a]), hi = std::max(hi, z[a]);
        for (double c : {t0, t1}) {
          if ((t[a] - c) * (t[b] - c) < 0) {
            const double zc = z[a] + (z[b] - z[a]) * (c - t[a]) / (t[b] - t[a]);
            lo = std::min(lo, zc), hi = std::max(hi, zc);
          }
        }
      }
      return lo <= hi;
    };
    // The columns whose interior the segment passes through (sampled every step / 8).
    const int samples = static_cast<int>(std::ceil(far / (step / 8))) + 1;
    long last = -1;
    for (int k = 0; k < samples; ++k) {
      const double tk = far * k / (samples - 1);
      const int i = static_cast<int>(std::floor((ax + tk * ux - x0) / step));
      const int j = static_cast<int>(std::floor((y1 - (ay + tk * uy)) / step));
      if (i < 0 || j < 0 || i >= nx || j >= ny) continue;
      const long cell = static_cast<long>(j) * nx + i;
      if (cell == last) continue;
      last = cell;
      // The segment's t-range within this column's square (Liang-Barsky).
      double t0 = 0, t1 = far;
      const double lo_x = x0 + i * step, hi_x = lo_x + step, hi_y = y1 - j * step,
                   lo_y = hi_y - step;
      const double o[2] = {ax, ay}, d[2] = {ux, uy}, lo2[2] = {lo_x, lo_y}, hi2[2] = {hi_x, hi_y};
      for (int q = 0; q < 2; ++q) {
        if (std::abs(d[q]) < 1e-12) continue;
        double ta = (lo2[q] - o[q]) / d[q], tb = (hi2[q] - o[q]) / d[q];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta), t1 = std::min(t1, tb);
      }
      double zlo, zhi;
      if (t0 > t1 || !extent(t0, t1, zlo, zhi) || zhi - zlo < dz / 2) continue;
      if (covered(i, j, zlo, zhi)) continue;
      adds.push_back({static_cast<std::size_t>(cell), zlo, zhi});
    }
  }
  for (const Add& a : adds) {
    inside[a.cell].push_back({a.lo, a.hi});
    open[a.cell] = 1;  // not a closed volume: flagged like the unclosed ones
  }
}

}  // namespace

Decomposition decompose_solid(const std::vector<const OGRPolygon*>& faces, double step, double dz) {
  Decomposition out;
  const std::vector<Tri> tris = triangles_of(faces);
  if (tris.empty()) return out;
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const Tri& t : tris) {
    for (int m = 0; m < 3; ++m) {
      x0 = std::min(x0, t.x[m]), x1 = std::max(x1, t.x[m]);
      y0 = std::min(y0, t.y[m]), y1 = std::max(y1, t.y[m]);
    }
  }
  const int nx = std::max(1, static_cast<int>(std::ceil((x1 - x0) / step)));
  const int ny = std::max(1, static_cast<int>(std::ceil((y1 - y0) / step)));
  // Column (i, j) is [x0 + i step, +step] x [y1 - (j+1) step, y1 - j step] (rows from the north,
  // as the raster that polygonize reads); its centre is sampled.
  std::vector<std::vector<double>> crossings(static_cast<std::size_t>(nx) * ny);
  for (const Tri& t : tris) {
    const double tx0 = std::min({t.x[0], t.x[1], t.x[2]}), tx1 = std::max({t.x[0], t.x[1], t.x[2]});
    const double ty0 = std::min({t.y[0], t.y[1], t.y[2]}), ty1 = std::max({t.y[0], t.y[1], t.y[2]});
    const int i0 = std::max(0, static_cast<int>(std::floor((tx0 - x0) / step - 0.5)));
    const int i1 = std::min(nx - 1, static_cast<int>(std::ceil((tx1 - x0) / step - 0.5)));
    const int j0 = std::max(0, static_cast<int>(std::floor((y1 - ty1) / step - 0.5)));
    const int j1 = std::min(ny - 1, static_cast<int>(std::ceil((y1 - ty0) / step - 0.5)));
    const double det =
        (t.y[1] - t.y[2]) * (t.x[0] - t.x[2]) + (t.x[2] - t.x[1]) * (t.y[0] - t.y[2]);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const double px = x0 + (i + 0.5) * step, py = y1 - (j + 0.5) * step;
        const double a =
            ((t.y[1] - t.y[2]) * (px - t.x[2]) + (t.x[2] - t.x[1]) * (py - t.y[2])) / det;
        const double b =
            ((t.y[2] - t.y[0]) * (px - t.x[2]) + (t.x[0] - t.x[2]) * (py - t.y[2])) / det;
        const double c = 1 - a - b;
        // Closed triangles: a centre on a shared edge is found twice at the same z (deduplicated
        // below), never missed.
        if (a < -1e-12 || b < -1e-12 || c < -1e-12) continue;
        crossings[static_cast<std::size_t>(j) * nx + i].push_back(a * t.z[0] + b * t.z[1] +
                                                                  c * t.z[2]);
      }
    }
  }
  // Each column's z-intervals inside the solid: its crossings paired.
  using Interval = std::pair<double, double>;
  std::vector<std::vector<Interval>> inside(crossings.size());
  std::vector<char> open(crossings.size(), 0);
  for (std::size_t c = 0; c < crossings.size(); ++c) {
    auto& zs = crossings[c];
    if (zs.empty()) continue;
    std::sort(zs.begin(), zs.end());
    std::vector<double> u;
    for (double z : zs)
      if (u.empty() || z - u.back() > 1e-4) u.push_back(z);
    // An unclosed surface (a deck modelled without its soffit, a pier without its foot, faces
    // that meet without sharing vertices) crosses a column an odd number of times. The
    // crossings are paired from the top down (roofs and deck tops are the surfaces city models
    // get right; gaps are in soffits and feet) and the lowest one left alone becomes a slab of
    // kOpenSlabM below it.
    if (u.size() % 2) {
      ++out.odd_columns;
      open[c] = 1;
      u.insert(u.begin(), u.front() - kOpenSlabM);
    }
    for (std::size_t k = 0; k < u.size(); k += 2) inside[c].push_back({u[k], u[k + 1]});
  }
  add_free_vertical_faces(faces, x0, y1, step, nx, ny, dz, inside, open);
  // Each column's intervals, rounded to dz, as a label shared by equal columns (a column of an
  // unclosed surface never merges with a closed one: the flag is part of the label).
  std::map<std::vector<long>, int> labels;
  std::vector<std::vector<long>> signature_of(1);  // label 0: empty
  std::vector<std::int32_t> label(crossings.size(), 0);
  for (std::size_t c = 0; c < crossings.size(); ++c) {
    auto& iv = inside[c];
    if (iv.empty()) continue;
    // Union of overlapping intervals (free vertical faces may overlap the paired ones).
    std::sort(iv.begin(), iv.end());
    std::vector<long> sig;
    for (const Interval& i : iv) {
      const long lo = std::lround(i.first / dz), hi = std::lround(i.second / dz);
      if (hi <= lo) continue;
      if (!sig.empty() && lo <= sig.back()) {
        sig.back() = std::max(sig.back(), hi);
      } else {
        sig.push_back(lo), sig.push_back(hi);
      }
    }
    if (sig.empty()) continue;
    sig.push_back(open[c] ? 1 : 0);
    auto [it, added] = labels.emplace(sig, static_cast<int>(signature_of.size()));
    if (added) signature_of.push_back(sig);
    label[c] = it->second;
  }
  if (labels.empty()) return out;
  // Equal neighbouring columns as polygons.
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  std::unique_ptr<GDALDataset> raster(mem->Create("", nx, ny, 1, GDT_Int32, nullptr));
  double gt[6] = {x0, step, 0, y1, 0, -step};
  raster->SetGeoTransform(gt);
  GDALRasterBand* band = raster->GetRasterBand(1);
  if (band->RasterIO(GF_Write, 0, 0, nx, ny, label.data(), nx, ny, GDT_Int32, 0, 0) != CE_None)
    return out;
  band->SetNoDataValue(0);
  GDALDriver* vmem = GetGDALDriverManager()->GetDriverByName("Memory");
  std::unique_ptr<GDALDataset> vec(vmem->Create("", 0, 0, 0, GDT_Unknown, nullptr));
  OGRLayer* layer = vec->CreateLayer("columns", nullptr, wkbPolygon, nullptr);
  OGRFieldDefn field("label", OFTInteger);
  layer->CreateField(&field);
  GDALPolygonize(band, band->GetMaskBand(), layer, 0, nullptr, nullptr, nullptr);
  layer->ResetReading();
  for (auto& f : *layer) {
    const int l = f->GetFieldAsInteger(0);
    const OGRGeometry* g = f->GetGeometryRef();
    if (l <= 0 || !g || wkbFlatten(g->getGeometryType()) != wkbPolygon) continue;
    const OGRPolygon* poly = g->toPolygon();
    Footprint fp;
    if (!poly->getExteriorRing() || !to_ring(*poly->getExteriorRing(), fp.outer)) continue;
    if (signed_area(fp.outer) < 0) std::reverse(fp.outer.begin(), fp.outer.end());
    for (int k = 0; k < poly->getNumInteriorRings(); ++k) {
      Ring hole;
      if (!to_ring(*poly->getInteriorRing(k), hole)) continue;
      if (signed_area(hole) > 0) std::reverse(hole.begin(), hole.end());
      fp.holes.push_back(std::move(hole));
    }
    const auto& sig = signature_of[static_cast<std::size_t>(l)];
    for (std::size_t k = 0; k + 1 < sig.size(); k += 2)
      out.columns.push_back({fp, static_cast<double>(sig[k]) * dz,
                             static_cast<double>(sig[k + 1]) * dz, sig.back() == 1});
  }
  return out;
}

}  // namespace canyon::city::detail
