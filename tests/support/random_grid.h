// random_grid.h: the tests' random grid maps (each cell blocked with a given
// probability, from a seed) for property tests over many small worlds.
#pragma once

#include <cstdint>
#include <random>

#include "navcore/grid.h"

namespace navcore::test {

inline GridMap random_grid(std::mt19937& rng, int size, unsigned percent) {
  GridMap g;
  g.width = g.height = size;
  g.blocked.resize(static_cast<std::size_t>(size * size));
  for (auto& c : g.blocked) c = (rng() % 100) < percent ? 1 : 0;
  return g;
}

inline GridMap random_grid(std::uint32_t seed, int size, unsigned percent) {
  std::mt19937 rng(seed);
  return random_grid(rng, size, percent);
}

}  // namespace navcore::test
