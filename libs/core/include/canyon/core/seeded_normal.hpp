#pragma once
// Reproducible random draws keyed by what they are for (a seed, an epoch, a satellite, a
// place), not by a generator's state: the same key gives the same draw on every machine, in
// every thread order. std::normal_distribution is not used because its algorithm is left to
// the standard library (different numbers under libstdc++ and libc++).

#include <cmath>
#include <cstdint>
#include <string_view>

namespace canyon {

// SplitMix64's finaliser (Steele, Lea and Flood, "Fast splittable pseudorandom number
// generators", OOPSLA 2014): a bijective 64-bit mix whose outputs pass BigCrush.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Folds a value into a key.
constexpr std::uint64_t combine_key(std::uint64_t key, std::uint64_t value) {
  return mix64(key ^ mix64(value));
}
constexpr std::uint64_t combine_key(std::uint64_t key, std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a, then mixed
  for (const char c : text) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ULL;
  return combine_key(key, h);
}

// A uniform draw in (0, 1): 53 bits of mix64(key), never 0.
inline double uniform_open(std::uint64_t key) {
  return (static_cast<double>(mix64(key) >> 11) + 0.5) * 0x1.0p-53;
}

// A standard normal draw for `key` (Box-Muller from two uniforms of the key).
inline double standard_normal(std::uint64_t key) {
  const double u1 = uniform_open(key), u2 = uniform_open(combine_key(key, 1));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

}  // namespace canyon
