#include "canyon/raytrace/terrain_occluders.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace canyon::raytrace {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = 3.14159265358979323846 / 180.0;
// A chamfer (1, sqrt 2) path is at most 1/cos(22.5 deg) longer than the straight line.
constexpr double kChamferOverestimate = 1.0823922002923940;
constexpr double kRoofBelowGround = 0.05;
}  // namespace

TerrainOccluders::TerrainOccluders(const city::Terrain& terrain, const TerrainOcclusion& o) {
  if (!o.receivers || terrain.nx() < 2 || terrain.ny() < 2) return;
  terrain_ = &terrain;
  const double step = terrain.step();
  k_ = std::max(1, static_cast<int>(std::lround(o.block_m / step)));
  const int cx = terrain.nx() - 1, cy = terrain.ny() - 1;  // grid cells
  nbx_ = (cx + k_ - 1) / k_;
  nby_ = (cy + k_ - 1) / k_;
  const double b = k_ * step;
  const std::size_t nb = static_cast<std::size_t>(nbx_) * static_cast<std::size_t>(nby_);

  // Lowest ground node of each block (its cells' corners).
  std::vector<double> lowest(nb, kInf);
  for (int j = 0; j < terrain.ny(); ++j) {
    for (int i = 0; i < terrain.nx(); ++i) {
      const double z = terrain.node(i, j);
      // A node on a block boundary belongs to the blocks on both sides.
      for (int bj = std::max(0, (j - 1) / k_); bj <= std::min(nby_ - 1, j / k_); ++bj) {
        for (int bi = std::max(0, (i - 1) / k_); bi <= std::min(nbx_ - 1, i / k_); ++bi) {
          double& m = lowest[static_cast<std::size_t>(bj) * nbx_ + bi];
          m = std::min(m, z);
        }
      }
    }
  }

  // Receivers' blocks start at their lowest ground (no receiver there stands lower); the cone
  // then spreads at tan(mask) per metre, by chamfer steps shortened so that a chamfer path is
  // never costlier than the straight line.
  const double tan_mask = std::tan(std::max(0.0, o.mask_deg) * kDeg);
  const double t = tan_mask / kChamferOverestimate;
  const double ortho = t * b, diag = t * b * std::sqrt(2.0);
  cone_.assign(nb, kInf);
  const auto& r = *o.receivers;
  const double gx0 = terrain.grid_x0(), gy0 = terrain.grid_y0();
  const int bi0 = std::clamp(static_cast<int>(std::floor((r[0] - gx0) / b)), 0, nbx_ - 1);
  const int bi1 = std::clamp(static_cast<int>(std::floor((r[2] - gx0) / b)), 0, nbx_ - 1);
  const int bj0 = std::clamp(static_cast<int>(std::floor((r[1] - gy0) / b)), 0, nby_ - 1);
  const int bj1 = std::clamp(static_cast<int>(std::floor((r[3] - gy0) / b)), 0, nby_ - 1);
  for (int bj = bj0; bj <= bj1; ++bj)
    for (int bi = bi0; bi <= bi1; ++bi)
      cone_[static_cast<std::size_t>(bj) * nbx_ + bi] =
          lowest[static_cast<std::size_t>(bj) * nbx_ + bi];
  const auto relax = [&](int bi, int bj, int di, int dj, double cost) {
    const int ni = bi + di, nj = bj + dj;
    if (ni < 0 || nj < 0 || ni >= nbx_ || nj >= nby_) return false;
    double& v = cone_[static_cast<std::size_t>(bj) * nbx_ + bi];
    const double c = cone_[static_cast<std::size_t>(nj) * nbx_ + ni] + cost;
    if (c < v) {
      v = c;
      return true;
    }
    return false;
  };
  // Forward and backward raster passes until nothing changes (two passes are exact for the
  // chamfer metric; the loop makes that a checked fact rather than an assumption).
  for (bool changed = true; changed;) {
    changed = false;
    for (int bj = 0; bj < nby_; ++bj) {
      for (int bi = 0; bi < nbx_; ++bi) {
        changed |= relax(bi, bj, -1, 0, ortho) | relax(bi, bj, 0, -1, ortho) |
                   relax(bi, bj, -1, -1, diag) | relax(bi, bj, 1, -1, diag);
      }
    }
    for (int bj = nby_ - 1; bj >= 0; --bj) {
      for (int bi = nbx_ - 1; bi >= 0; --bi) {
        changed |= relax(bi, bj, 1, 0, ortho) | relax(bi, bj, 0, 1, ortho) |
                   relax(bi, bj, 1, 1, diag) | relax(bi, bj, -1, 1, diag);
      }
    }
  }
  // Block centres stand for any point of a block: the receiver and the ground point may each be
  // half a block diagonal nearer each other than the centres are.
  const double margin = tan_mask * std::sqrt(2.0) * b;
  for (double& v : cone_) v += std::max(0.0, o.receiver_agl_m) - margin;

  base_ = terrain.min() - 1.0;
  for (int bj = 0; bj < nby_; ++bj) {
    for (int bi = 0; bi < nbx_; ++bi) {
      const std::size_t c = static_cast<std::size_t>(bj) * nbx_ + bi;
      const double top = lowest[c] - kRoofBelowGround;
      if (!(top > cone_[c]) || top <= base_) continue;
      const double x0 = gx0 + bi * b, y0 = gy0 + bj * b;
      blocks_.push_back(
          {x0, y0, std::min(x0 + b, gx0 + cx * step), std::min(y0 + b, gy0 + cy * step), top});
    }
  }
}

bool TerrainOccluders::may_block(int i, int j, double z) const {
  if (k_ == 0) return false;
  const int bi = std::min(i / k_, nbx_ - 1), bj = std::min(j / k_, nby_ - 1);
  return z > cone_[static_cast<std::size_t>(bj) * nbx_ + bi];
}

}  // namespace canyon::raytrace
