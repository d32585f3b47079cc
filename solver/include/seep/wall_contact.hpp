// Kinematic wall contact (solver.wall_contact): water that has come closer to a wall than the
// water's first lattice row (dx/2 from the face) may not move further into it. The projection
// holds the water off a wall on average only: a free-surface particle (P = 0: a jet's tip, a
// thin front, the spray of an impact) has no pressure row, and a normal velocity that changes
// sign from particle to particle is nearly invisible to it (docs/surface-stability.md). This
// is the no-penetration condition v.n >= 0 applied to each particle in contact, as MPS and ISPH
// codes apply it by a collision rule; the tangential velocity is kept (docs/method.md, section
// 4).
#pragma once

#include "seep/neighbor_search.hpp"
#include "seep/particles.hpp"
#include "seep/sph_operators.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace seep {

template <int Dim> class WallContact {
public:
  /// dx: the lattice spacing, the distance along a wall's normal between the first wall layer
  /// (dx/2 inside the face) and the water's first row (dx/2 outside it).
  explicit WallContact(double dx) : reach_(dx * (1.0 - 1e-9)), half_(0.5 * dx) {}

  /// Per water particle and axis, +1 or -1 where it is in contact with a wall on the lower or
  /// upper side along that axis (the direction out of the wall), 0 elsewhere. Contact: a
  /// boundary particle lies closer than dx along one axis and within dx/2 of the water along
  /// the others (the wall particle facing it, not a diagonal one, which would read a wall
  /// beside the water as a floor under it), so the water is closer to the wall than its first
  /// row would be. Walls are the domain's faces and box solids, so one axis is a wall's normal;
  /// at a corner two are.
  void find_contacts(const ParticleStore<Dim>& p, const NeighborList& list,
                     const PairData<Dim>& pairs) {
    const std::int64_t n = static_cast<std::int64_t>(p.size());
    side_.assign(p.size(), std::array<signed char, Dim>{});
#pragma omp parallel for schedule(static, kParticleChunk)
    for (std::int64_t i = 0; i < n; ++i) {
      if (p.type[i] != ParticleType::fluid) continue;
      for (std::int64_t k = list.begin(i); k < list.end(i); ++k) {
        if (p.type[list.index[k]] == ParticleType::fluid) continue;
        const Vec<Dim> r = pairs.r(i, k); // x_i - x_j: from the wall particle to the water
        for (int axis = 0; axis < Dim; ++axis) {
          if (std::abs(r[axis]) >= reach_) continue;
          bool facing = true;
          for (int d = 0; d < Dim; ++d)
            facing = facing && (d == axis || std::abs(r[d]) <= half_);
          if (facing && std::abs(r[axis]) > half_) side_[i][axis] = r[axis] > 0 ? 1 : -1;
        }
      }
    }
  }

  /// Removes from each vector (a velocity or a displacement) its components into the walls
  /// that the particle is in contact with.
  void remove_inward(std::vector<Vec<Dim>>& u) const {
    for (std::size_t i = 0; i < side_.size(); ++i)
      for (int d = 0; d < Dim; ++d)
        if (side_[i][d] * u[i][d] < 0.0) u[i][d] = 0.0;
  }

private:
  double reach_, half_;
  std::vector<std::array<signed char, Dim>> side_;
};

} // namespace seep
