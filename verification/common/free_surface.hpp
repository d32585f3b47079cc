// Where a tank's free surface is: the mean height of the top particle row.
#pragma once

#include "seep/particles.hpp"

#include <algorithm>
#include <cstddef>

namespace seep::verification {

/// Mean height of the water particles within dx/2 of the highest one.
template <int Dim> double top_row_height(const ParticleStore<Dim>& p, double dx) {
  double top = -1e300;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == ParticleType::fluid) top = std::max(top, p.position[i][Dim - 1]);
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == ParticleType::fluid && p.position[i][Dim - 1] > top - 0.5 * dx) {
      sum += p.position[i][Dim - 1];
      ++n;
    }
  return sum / n;
}

} // namespace seep::verification
