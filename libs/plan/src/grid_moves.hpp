#pragma once
// Internal: the 8-connected move rule of plan::Grid as index arithmetic, the octile distance,
// and the open lists (a 4-ary heap, a radix heap) of the search kernels (A*, Dijkstra trees,
// the 3D search). Same rule as Grid::can_move (no corner cutting), but
// the eight neighbours of a cell are read once per expansion, and interior cells (all but the
// grid's border) skip the bounds checks.

#include <cstdint>
#include <utility>
#include <vector>

#include "canyon/plan/grid.hpp"
#include "canyon/plan/search.hpp"

namespace canyon::plan::detail {

inline constexpr double kSqrt2 = 1.4142135623730951;

// Move i: (dx, dy); the four straight moves first. kMoveLength in cells.
inline constexpr int kMoveDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
inline constexpr int kMoveDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
inline constexpr double kMoveLength[8] = {1, 1, 1, 1, kSqrt2, kSqrt2, kSqrt2, kSqrt2};

// Length in cells of the shortest 8-connected path over (dx, dy) with no obstacles.
inline double octile(int dx, int dy) {
  dx = dx < 0 ? -dx : dx, dy = dy < 0 ? -dy : dy;
  return (dx > dy ? dx : dy) + (kSqrt2 - 1.0) * (dx < dy ? dx : dy);
}

// Index offsets of the eight moves on a grid of width w.
struct MoveOffsets {
  long d[8];
  explicit MoveOffsets(int w) {
    for (int i = 0; i < 8; ++i) d[i] = kMoveDx[i] + static_cast<long>(kMoveDy[i]) * w;
  }
};

// Bit i set when move i from cell (x, y) = index `node` is allowed.
inline unsigned allowed_moves(const Grid& g, const MoveOffsets& o, std::size_t node, int x, int y) {
  unsigned free_bits = 0;
  if (x > 0 && y > 0 && x + 1 < g.width && y + 1 < g.height) {
    const std::uint8_t* b = g.blocked.data() + node;
    for (int i = 0; i < 8; ++i) free_bits |= static_cast<unsigned>(b[o.d[i]] == 0) << i;
  } else {
    for (int i = 0; i < 8; ++i)
      free_bits |= static_cast<unsigned>(g.free({x + kMoveDx[i], y + kMoveDy[i]})) << i;
  }
  // A diagonal (dx, dy) also needs the straight moves (dx, 0) and (0, dy): bits
  // 4 = E & N(+y), 5 = E & S(-y), 6 = W & N, 7 = W & S.
  const unsigned e = free_bits & 1u, w = (free_bits >> 1) & 1u, n = (free_bits >> 2) & 1u,
                 s = (free_bits >> 3) & 1u;
  const unsigned diag_ok = (e & n) << 4 | (e & s) << 5 | (w & n) << 6 | (w & s) << 7;
  return (free_bits & 0x0fu) | (free_bits & diag_ok);
}

// Min-heap of (key, node) over a caller's vector (reused between searches), lazy deletion by
// the caller, with the RadixHeap interface; 4-ary: half the levels of a binary heap, and a
// node's children share a cache line.
class QuadHeap {
 public:
  explicit QuadHeap(std::vector<OpenEntry>& storage) : a_(storage) { a_.clear(); }
  bool empty() const { return a_.empty(); }
  void push(double key, unsigned node) {
    std::size_t i = a_.size();
    a_.push_back({key, node});
    while (i > 0) {
      const std::size_t p = (i - 1) / 4;
      if (!(key < a_[p].key)) break;
      a_[i] = a_[p];
      i = p;
    }
    a_[i] = {key, node};
  }
  // Requires !empty().
  std::pair<double, unsigned> pop() {
    const OpenEntry top = a_.front();
    const OpenEntry last = a_.back();
    a_.pop_back();
    const std::size_t n = a_.size();
    if (n == 0) return {top.key, top.node};
    std::size_t i = 0;
    for (;;) {
      const std::size_t c = 4 * i + 1;
      if (c >= n) break;
      std::size_t best = c;
      const std::size_t end = c + 4 < n ? c + 4 : n;
      for (std::size_t k = c + 1; k < end; ++k) {
        if (a_[k].key < a_[best].key) best = k;
      }
      if (!(a_[best].key < last.key)) break;
      a_[i] = a_[best];
      i = best;
    }
    a_[i] = last;
    return {top.key, top.node};
  }

 private:
  std::vector<OpenEntry>& a_;
};

// Monotone priority queue (radix heap, Ahuja et al. 1990) for non-negative double keys that never
// go below the last key popped: Dijkstra, and A* with a consistent heuristic. The bit pattern
// of a non-negative double orders like its value, so entries are bucketed by the highest bit in
// which their key differs from the last popped one; a push is O(1) and a pop re-buckets only
// the entries of the first non-empty bucket. A key computed a rounding error below the last
// popped one (A* along a straight optimal line, where f is constant in exact arithmetic) is
// raised to it.
class RadixHeap {
 public:
  void clear() {
    for (auto& b : buckets_) b.clear();
    size_ = 0;
    last_ = 0;
  }
  bool empty() const { return size_ == 0; }
  std::size_t size() const { return size_; }
  void push(double key, unsigned node) {
    std::uint64_t k = bits(key);
    if (k < last_) k = last_;
    buckets_[bucket(k)].push_back({k, node});
    ++size_;
  }
  // Requires !empty().
  std::pair<double, unsigned> pop() {
    if (buckets_[0].empty()) {
      std::size_t i = 1;
      while (buckets_[i].empty()) ++i;
      auto& from = buckets_[i];
      std::uint64_t least = from[0].key;
      for (const Item& e : from) least = e.key < least ? e.key : least;
      last_ = least;
      for (const Item& e : from) buckets_[bucket(e.key)].push_back(e);
      from.clear();
    }
    const Item e = buckets_[0].back();
    buckets_[0].pop_back();
    --size_;
    double key;
    __builtin_memcpy(&key, &e.key, sizeof key);
    return {key, e.node};
  }

 private:
  struct Item {
    std::uint64_t key;
    unsigned node;
  };
  static std::uint64_t bits(double key) {
    std::uint64_t k;
    __builtin_memcpy(&k, &key, sizeof k);
    return k;
  }
  std::size_t bucket(std::uint64_t k) const {
    const std::uint64_t x = k ^ last_;
    return x == 0 ? 0 : 64 - static_cast<std::size_t>(__builtin_clzll(x));
  }
  std::vector<Item> buckets_[65];
  std::size_t size_ = 0;
  std::uint64_t last_ = 0;
};

}  // namespace canyon::plan::detail
