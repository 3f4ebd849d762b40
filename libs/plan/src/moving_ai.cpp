#include "canyon/plan/moving_ai.hpp"

#include <fstream>
#include <sstream>

#include "canyon/core/error.hpp"

namespace canyon::plan {

Grid read_moving_ai_map(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open");
  Grid g;
  std::string line, key;
  long n = 0;
  bool in_map = false;
  int row = 0;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!in_map) {
      std::istringstream s(line);
      s >> key;
      if (key == "type") continue;
      if (key == "height" || key == "width") {
        int v = -1;
        if (!(s >> v) || v <= 0 || v > 100000) throw InputError(path, n, "bad " + key);
        (key == "height" ? g.height : g.width) = v;
      } else if (key == "map") {
        if (g.width <= 0 || g.height <= 0)
          throw InputError(path, n, "'map' before 'height' and 'width'");
        g.blocked.assign(g.size(), 1);
        in_map = true;
      } else if (!key.empty()) {
        throw InputError(path, n, "unknown header line '" + line + "'");
      }
      continue;
    }
    if (row >= g.height) {
      if (line.empty()) continue;
      throw InputError(path, n, "more rows than height " + std::to_string(g.height));
    }
    if (static_cast<int>(line.size()) != g.width) {
      throw InputError(
          path, n,
          "row of " + std::to_string(line.size()) + " cells, expected " + std::to_string(g.width));
    }
    for (int x = 0; x < g.width; ++x) {
      const char c = line[static_cast<std::size_t>(x)];
      bool free = false;
      switch (c) {
        case '.':
        case 'G':
        case 'S':
          free = true;
          break;
        case '@':
        case 'O':
        case 'T':
        case 'W':
          free = false;
          break;
        default:
          throw InputError(
              path, n,
              std::string("unknown terrain '") + c + "' in column " + std::to_string(x + 1));
      }
      g.blocked[g.index({x, row})] = free ? 0 : 1;
    }
    ++row;
  }
  if (!in_map) throw InputError(path, n, "no 'map' line");
  if (row != g.height)
    throw InputError(path, n, std::to_string(row) + " rows, expected " + std::to_string(g.height));
  return g;
}

std::vector<ScenarioProblem> read_moving_ai_scen(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open");
  std::vector<ScenarioProblem> out;
  std::string line;
  long n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line.rfind("version", 0) == 0) continue;
    std::istringstream s(line);
    ScenarioProblem p;
    int w = 0, h = 0;
    if (!(s >> p.bucket >> p.map >> w >> h >> p.start.x >> p.start.y >> p.goal.x >> p.goal.y >>
          p.optimal)) {
      throw InputError(path, n, "expected 'bucket map width height sx sy gx gy optimal'");
    }
    out.push_back(p);
  }
  return out;
}

}  // namespace canyon::plan
