// Particle shifting: the displacement that keeps the water's particles spread after the move.
// One class per rule, chosen by solver.shifting (docs/method.md, section 5, item 6).
#pragma once

#include "seep/neighbor_search.hpp"
#include "seep/particles.hpp"
#include "seep/scene_choices.hpp"
#include "seep/sph_operators.hpp"
#include "seep/wall_contact.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace seep {

/// What a shifting rule reads: the step's neighbors and pair data, the particle volumes V_j,
/// the surface flags, grad C (the concentration gradient, walls mirrored; built when
/// needs_grad_c), the number densities n_i, the lattice shares (eps_W in pore-water lattices,
/// else 1), n_0, the lattice spacing dx, the kernel's h and the wall contact (null without one).
template <int Dim> struct ShiftingState {
  const NeighborList& list;
  const PairData<Dim>& pairs;
  std::span<const double> volume;
  std::span<const std::uint8_t> surface;
  std::span<const Vec<Dim>> grad_c;
  std::span<const double> number_density; // n_i
  std::span<const double> lattice;        // eps_W or 1
  double n0, dx, h;
  const WallContact<Dim>* contact;
};

template <int Dim> class ParticleShifting {
public:
  virtual ~ParticleShifting() = default;
  /// Moves the water particles by the shift, before the move with the velocity.
  virtual void shift(ParticleStore<Dim>& p, const ShiftingState<Dim>& s) const = 0;
  /// Whether shift() reads grad C (the stepper then builds it).
  virtual bool needs_grad_c() const = 0;
};

/// No shifting: the particles move with the velocity alone.
template <int Dim> class NoShifting final : public ParticleShifting<Dim> {
public:
  void shift(ParticleStore<Dim>&, const ShiftingState<Dim>&) const override {}
  bool needs_grad_c() const override { return false; }
};

/// Fickian shifting (Lind et al. 2012): dr_i = -D grad C_i, C_i = sum_j V_j W_ij, D = c h^2,
/// capped at 0.2 dx. At the free surface and next to it (a surface particle among the
/// neighbors) only the tangential part, dr - (dr.n) n: there grad C points out of the water
/// (the truncated support), and its normal part would pull particles off the surface. The
/// normal n = -grad C / |grad C| at a surface particle, the W-weighted mean of the surface
/// neighbors' normals next to it. Sparse splash (n_i < 0.6 n_0) has no normal to speak of and
/// is not shifted. *Why the surface band is shifted at all:* left out, it is where the
/// particles clump and disorder grows in a moving free-surface flow (docs/method.md, section 5,
/// item 6).
///
/// The shifted particle's velocity is kept (`ShiftedVelocity::kept`), or brought to its new
/// position by the Taylor expansion v_i + dr_i . grad v_i (`ShiftedVelocity::taylor`, as Lind et
/// al. 2012 and Xu et al. 2009 do), grad v_i the corrected gradient over the water neighbors
/// (a wall's velocity is the viscous term's no-slip value, not the flow's). Kept, the shift
/// moves the velocity field against the particles wherever it is not uniform.
template <int Dim> class FickianShifting final : public ParticleShifting<Dim> {
public:
  using ShiftedVelocity = seep::ShiftedVelocity; // solver.shifting_velocity
  /// coefficient: c in D = c h^2.
  FickianShifting(double coefficient, ShiftedVelocity velocity)
      : coefficient_(coefficient), velocity_(velocity) {}

  void shift(ParticleStore<Dim>& p, const ShiftingState<Dim>& s) const override {
    const double D = coefficient_ * s.h * s.h;
    const double cap = 0.2 * s.dx;
    const std::size_t n = p.size();
    const std::span<const Vec<Dim>> grad_c = s.grad_c;
    auto in_pore_lattice = [&](std::int64_t i) { return s.lattice[i] < 1.0 - 1e-9; };
    std::vector<Vec<Dim>> normal(n, Vec<Dim>::Zero());
    for (std::size_t i = 0; i < n; ++i)
      if (s.surface[i] && grad_c[i].norm() > 0) normal[i] = -grad_c[i].normalized();
    std::vector<Vec<Dim>> dr(n, Vec<Dim>::Zero());
#pragma omp parallel for schedule(static, kParticleChunk)
    for (std::int64_t i = 0; i < static_cast<std::int64_t>(n); ++i) {
      // Not in or near pore-water lattices: there the particles are sparser on purpose. Open
      // water's kernel-averaged porosity is 1 only to rounding (a sum of normalised weights),
      // so the test allows for it: a strict < 1 had switched shifting off everywhere.
      if (p.type[i] != ParticleType::fluid || in_pore_lattice(i)) continue;
      bool skip = false, near = s.surface[i], wall = false;
      Vec<Dim> nrm = normal[i];
      for (std::int64_t k = s.list.begin(i); k < s.list.end(i); ++k) {
        const auto j = s.list.index[k];
        skip |= in_pore_lattice(j);
        wall |= p.type[j] != ParticleType::fluid;
        if (s.surface[j]) {
          near = true;
          if (!s.surface[i]) nrm += s.pairs.w(i, k) * normal[j];
        }
      }
      // Where the surface meets a wall, the wall above the water line skews -grad C off the
      // surface normal, and the tangential shift of that skewed normal moved still water
      // (0.006 -> 0.013 m/s in a still tank): there the surface band is not shifted.
      if (skip || (near && wall)) continue;
      Vec<Dim> d = -D * grad_c[i];
      if (near) {
        if (s.number_density[i] < 0.6 * s.n0 || nrm.norm() == 0) continue;
        nrm.normalize();
        d -= d.dot(nrm) * nrm;
      }
      const double len = d.norm();
      if (len > cap) d *= cap / len;
      dr[i] = d;
    }
    if (s.contact) s.contact->remove_inward(dr);
    if (velocity_ == ShiftedVelocity::taylor) taylor_velocity(p, s, dr);
    for (std::size_t i = 0; i < n; ++i)
      p.position[i] += dr[i];
  }
  bool needs_grad_c() const override {
    return true;
  }

private:
  // v_i += (grad v_i)^T dr_i, every gradient from the unshifted velocities.
  void taylor_velocity(ParticleStore<Dim>& p, const ShiftingState<Dim>& s,
                       const std::vector<Vec<Dim>>& dr) const {
    const std::size_t n = p.size();
    auto water = [&](std::int64_t j) { return p.type[j] == ParticleType::fluid; };
    const std::span<const Vec<Dim>> v(p.velocity);
    std::vector<Vec<Dim>> dv(n, Vec<Dim>::Zero());
#pragma omp parallel for schedule(static, kParticleChunk)
    for (std::int64_t i = 0; i < static_cast<std::int64_t>(n); ++i) {
      if (!water(i) || dr[i].squaredNorm() == 0) continue;
      const Mat<Dim> grad = gradient_correction_at(i, s.list, s.pairs, s.volume, water) *
                            velocity_gradient_sum(i, s.list, s.pairs, s.volume, v, water);
      dv[i] = grad.transpose() * dr[i];
    }
    for (std::size_t i = 0; i < n; ++i)
      p.velocity[i] += dv[i];
    if (s.contact) s.contact->remove_inward(p.velocity);
  }

  double coefficient_;
  ShiftedVelocity velocity_;
};

} // namespace seep
