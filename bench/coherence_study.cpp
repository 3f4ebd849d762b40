// Issue 23 groundwork: how much of a layer's ray-tracing answer changes from one epoch to the
// next, i.e. what an incremental tracer could skip. The Manhattan model at 1 m, receivers 2 m
// above the ground datum, every satellite above 10 deg, epochs every STEP seconds over
// 2026-04-27 14:00-15:00 UTC, each traced from scratch by the fast engine; per pair of
// consecutive epochs, for the satellites in both skies: the fraction of (cell, satellite) pairs
// whose class changes, whose reflecting wall changes, of cells with any such change, and the
// largest extra-path change where the wall stays the same; and the time per epoch.
// Second table: how many pairs a tracer that retraces only a band of r cells around the previous
// epoch's answer boundaries (cells whose neighbour has another class or wall) would retrace, and
// how many of the pairs that do change lie outside such a band (an exact band scheme must catch
// every one of them, so its band cannot be narrower than what this column shows).
// Third: over the whole hour, the share of (cell, satellite) pairs whose answer never changes,
// and changes at most twice (pairs of a satellite in at least two consecutive epochs).
// Run: build/release/canyon_coherence_study [STEP_S=60]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "canyon/city/city_model.hpp"
#include "canyon/gnss/nav_file.hpp"
#include "canyon/gnss/sky.hpp"
#include "canyon/raytrace/engine.hpp"
#include "canyon/raytrace/scene_frame.hpp"
#include "manhattan_layer.hpp"

using namespace canyon;

namespace {

const std::string kData = CANYON_SHARED_DATASETS;

constexpr int kBands[] = {1, 2, 4, 8};
constexpr int kFar = 9;  // distances are capped here (above the widest band)

// Chebyshev distance (in cells, capped at kFar) of every cell of one satellite's slice to the
// nearest cell whose 8-neighbourhood holds another answer (class and wall; cells in buildings
// are an answer of their own): two chamfer passes.
void boundary_distance(const raytrace::GridResult& r, std::size_t s, int nx, int ny,
                       std::vector<std::int64_t>& key, std::vector<std::uint8_t>& dist) {
  const std::size_t cells = r.cells;
  key.resize(cells);
  dist.assign(cells, kFar);
  for (std::size_t c = 0; c < cells; ++c) {
    const std::size_t k = r.at(s, c);
    key[c] = r.inside[c] ? -1
                         : (static_cast<std::int64_t>(r.wall[k]) + 2) * 8 +
                               static_cast<std::int64_t>(r.cls[k]);
  }
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const std::size_t c = static_cast<std::size_t>(j) * nx + i;
      for (int dj = -1; dj <= 1 && dist[c]; ++dj) {
        for (int di = -1; di <= 1; ++di) {
          const int a = i + di, b = j + dj;
          if (a < 0 || b < 0 || a >= nx || b >= ny) continue;
          if (key[static_cast<std::size_t>(b) * nx + a] != key[c]) {
            dist[c] = 0;
            break;
          }
        }
      }
    }
  }
  const auto relax = [&](std::size_t c, int a, int b) {
    if (a < 0 || b < 0 || a >= nx || b >= ny) return;
    const std::uint8_t d = dist[static_cast<std::size_t>(b) * nx + a];
    if (d + 1 < dist[c]) dist[c] = static_cast<std::uint8_t>(d + 1);
  };
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const std::size_t c = static_cast<std::size_t>(j) * nx + i;
      relax(c, i - 1, j), relax(c, i - 1, j - 1), relax(c, i, j - 1), relax(c, i + 1, j - 1);
    }
  }
  for (int j = ny - 1; j >= 0; --j) {
    for (int i = nx - 1; i >= 0; --i) {
      const std::size_t c = static_cast<std::size_t>(j) * nx + i;
      relax(c, i + 1, j), relax(c, i + 1, j + 1), relax(c, i, j + 1), relax(c, i - 1, j + 1);
    }
  }
}

struct Epoch {
  std::vector<std::string> ids;
  std::vector<raytrace::Vec3> sats;
  raytrace::GridResult result;
  double seconds = 0;
};

}  // namespace

int main(int argc, char** argv) {
  const double step = argc > 1 ? std::atof(argv[1]) : 60.0;
  const bench::ManhattanLayer l(kData, 1.0, 2.0);
  const raytrace::GridLayer& grid = l.grid;
  gnss::NavigationSet nav;
  const geo::GpsTime start = geo::parse_iso8601("2026-04-27T14:00:00Z");
  gnss::load_nav_file(nav, kData + "/gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz", start);
  nav.finalize();
  const auto engine = raytrace::make_fast_engine(*l.scene);

  std::printf(
      "Manhattan model, %d x %d cells at 1 m, z = 2 m, epochs every %.0f s, 14:00-15:00 UTC\n\n",
      grid.nx, grid.ny, step);
  std::printf(
      "| epochs | satellites | trace s/epoch | class changes (mean / max) | wall changes "
      "(mean / max) | cells with a change (mean / max) | extra path change, same wall, max (m) "
      "|\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  Epoch prev, cur;
  std::vector<double> cls_f, wall_f, cell_f, secs;
  double extra_max = 0;
  // Per band width: pairs within the band of the previous epoch's boundaries, and changed pairs
  // outside it (summed over every pair of epochs).
  double band_pairs[std::size(kBands)] = {}, band_missed[std::size(kBands)] = {};
  double all_pairs = 0, all_changed = 0;
  std::map<std::string, std::vector<std::uint8_t>> changes;  // per satellite id, per cell
  std::vector<std::int64_t> key;
  std::vector<std::uint8_t> dist;
  std::size_t sats_total = 0;
  const int n = static_cast<int>(std::lround(3600.0 / step));
  for (int k = 0; k <= n; ++k) {
    const bench::SceneSky sky = bench::scene_sky(nav, *l.frame, start + k * step, 10);
    cur.ids = sky.ids;
    cur.sats = sky.positions;
    const auto t0 = std::chrono::steady_clock::now();
    engine->trace_grid(grid, cur.sats, cur.result);
    cur.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    secs.push_back(cur.seconds);
    sats_total += cur.sats.size();
    if (k > 0) {
      std::map<std::string, std::size_t> before;
      for (std::size_t s = 0; s < prev.ids.size(); ++s) before[prev.ids[s]] = s;
      std::size_t pairs = 0, cls = 0, wall = 0;
      std::vector<char> changed(cur.result.cells, 0);
      for (std::size_t s = 0; s < cur.ids.size(); ++s) {
        const auto it = before.find(cur.ids[s]);
        if (it == before.end()) continue;
        boundary_distance(prev.result, it->second, grid.nx, grid.ny, key, dist);
        auto& count = changes[cur.ids[s]];
        count.resize(cur.result.cells, 0);
        for (std::size_t c = 0; c < cur.result.cells; ++c) {
          if (cur.result.inside[c]) continue;
          const std::size_t a = prev.result.at(it->second, c), b = cur.result.at(s, c);
          ++pairs;
          const bool dc = prev.result.cls[a] != cur.result.cls[b];
          const bool dw = prev.result.wall[a] != cur.result.wall[b];
          all_changed += (dc || dw);
          if ((dc || dw) && count[c] < 255) ++count[c];
          for (std::size_t q = 0; q < std::size(kBands); ++q) {
            const bool in_band = dist[c] <= kBands[q];
            band_pairs[q] += in_band;
            band_missed[q] += (dc || dw) && !in_band;
          }
          cls += dc;
          wall += dw;
          changed[c] |= static_cast<char>(dc || dw);
          if (!dw && cur.result.wall[b] >= 0)
            extra_max =
                std::max(extra_max, static_cast<double>(std::abs(prev.result.extra_path_m[a] -
                                                                 cur.result.extra_path_m[b])));
        }
      }
      std::size_t street = 0, any = 0;
      for (std::size_t c = 0; c < cur.result.cells; ++c)
        if (!cur.result.inside[c]) ++street, any += changed[c];
      all_pairs += static_cast<double>(pairs);
      cls_f.push_back(100.0 * static_cast<double>(cls) / static_cast<double>(pairs));
      wall_f.push_back(100.0 * static_cast<double>(wall) / static_cast<double>(pairs));
      cell_f.push_back(100.0 * static_cast<double>(any) / static_cast<double>(street));
    }
    std::swap(prev, cur);
  }
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return s / static_cast<double>(v.size());
  };
  auto max = [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); };
  std::printf(
      "| %d | %.1f mean | %.3f | %.3f %% / %.3f %% | %.3f %% / %.3f %% | %.2f %% / %.2f %% | %.3f "
      "|\n",
      n + 1, static_cast<double>(sats_total) / (n + 1), mean(secs), mean(cls_f), max(cls_f),
      mean(wall_f), max(wall_f), mean(cell_f), max(cell_f), extra_max);
  std::printf(
      "\nPairs changed (class or wall): %.3f %%. A band of r cells around the previous epoch's "
      "answer boundaries:\n\n| r (cells) | pairs in the band | changed pairs outside it (%% of "
      "changed) |\n|---|---|---|\n",
      100.0 * all_changed / all_pairs);
  for (std::size_t q = 0; q < std::size(kBands); ++q) {
    std::printf("| %d | %.2f %% | %.3f %% |\n", kBands[q], 100.0 * band_pairs[q] / all_pairs,
                100.0 * band_missed[q] / all_changed);
  }
  double tracked = 0, never = 0, at_most_two = 0;
  for (const auto& [id, count] : changes) {
    for (std::size_t c = 0; c < count.size(); ++c) {
      if (prev.result.inside[c]) continue;
      tracked += 1;
      never += count[c] == 0;
      at_most_two += count[c] <= 2;
    }
  }
  std::printf(
      "\nOver the hour: pairs whose answer never changes %.2f %%, changes at most twice "
      "%.2f %%\n",
      100.0 * never / tracked, 100.0 * at_most_two / tracked);
  return 0;
}
