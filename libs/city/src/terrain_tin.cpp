// The ground through the buildings' base vertices: a CGAL Delaunay triangulation, linear in
// each triangle, resampled on a grid. On a plane it is exact (a linear interpolation of a plane
// is the plane); on curved ground its error is about the curvature times the squared distance
// between bases.
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <cmath>
#include <stdexcept>

#include "canyon/city/terrain.hpp"

namespace canyon::city {
namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<double, K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb>;
using Delaunay = CGAL::Delaunay_triangulation_2<K, Tds>;
}  // namespace

Terrain Terrain::from_points(const std::vector<GroundPoint>& points, double x0, double y0,
                             double x1, double y1, double step) {
  if (points.empty()) throw std::invalid_argument("no ground points");
  std::vector<std::pair<K::Point_2, double>> pts;
  pts.reserve(points.size());
  for (const auto& p : points) pts.emplace_back(K::Point_2(p.x, p.y), p.z);
  Delaunay dt(pts.begin(), pts.end());
  const int nx = std::max(2, static_cast<int>(std::ceil((x1 - x0) / step)) + 3);
  const int ny = std::max(2, static_cast<int>(std::ceil((y1 - y0) / step)) + 3);
  const double gx0 = x0 - step, gy0 = y0 - step;
  std::vector<float> z(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
  Delaunay::Face_handle hint;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const K::Point_2 q(gx0 + i * step, gy0 + j * step);
      double v = 0;
      const Delaunay::Face_handle f =
          dt.dimension() == 2 ? dt.locate(q, hint) : Delaunay::Face_handle();
      if (f != Delaunay::Face_handle() && !dt.is_infinite(f)) {
        hint = f;
        const K::Point_2 &a = f->vertex(0)->point(), &b = f->vertex(1)->point(),
                         &c = f->vertex(2)->point();
        const double det = (b.y() - c.y()) * (a.x() - c.x()) + (c.x() - b.x()) * (a.y() - c.y());
        const double la =
            ((b.y() - c.y()) * (q.x() - c.x()) + (c.x() - b.x()) * (q.y() - c.y())) / det;
        const double lb =
            ((c.y() - a.y()) * (q.x() - c.x()) + (a.x() - c.x()) * (q.y() - c.y())) / det;
        v = la * f->vertex(0)->info() + lb * f->vertex(1)->info() +
            (1 - la - lb) * f->vertex(2)->info();
      } else {
        v = dt.nearest_vertex(q)->info();  // beyond the bases' hull: the nearest base
      }
      z[static_cast<std::size_t>(j) * nx + i] = static_cast<float>(v);
    }
  }
  return terrain_from_grid(
      GroundSource::BuildingBases,
      "TIN through " + std::to_string(dt.number_of_vertices()) + " building base vertices", gx0,
      gy0, step, nx, ny, std::move(z), 0);
}

}  // namespace canyon::city
