// Wall and dummy particles' pressure: what the PPE, the divergence and the pressure gradient make
// of the boundary particles. One class per model, chosen by solver.wall_pressure (docs/method.md,
// section 4).
#pragma once

#include "seep/neighbor_search.hpp"
#include "seep/particles.hpp"
#include "seep/sph_operators.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace seep {

/// A particle's pressure and density as a pressure gradient reads them.
struct PressureSample {
  double pressure, density;
};

/// What a boundary particle's PPE row reads: the particles (the wall's own velocity v_w), the
/// step's neighbors and pair data, the water's v*' (v* less the hydrostatic split's dt k g_s),
/// the Morris weights' eta^2 and scale, rho_0, dt and the lattice volume V_0 = 1/n_0.
template <int Dim> struct WallRow {
  const ParticleStore<Dim>& particles;
  const NeighborList& list;
  const PairData<Dim>& pairs;
  std::span<const Vec<Dim>> vstar;
  double eta2, laplacian_scale, rho0, dt, v0;
};

template <int Dim> class WallPressure {
public:
  virtual ~WallPressure() = default;
  /// Whether boundary particles with a water neighbor are PPE unknowns, each with its own row
  /// (row_source) and coupled to the water rows.
  virtual bool boundary_unknowns() const = 0;
  /// Whether the water rows' divergence counts the wall neighbors (at rest).
  virtual bool divergence_counts_walls() const = 0;
  /// The source of boundary particle i's row (boundary_unknowns() only).
  virtual double row_source(const WallRow<Dim>& s, std::int64_t i) const = 0;
  /// A boundary neighbor as grad P of a water particle sees it: `water` is that particle's
  /// sample, `wall` the neighbor's, r = x_water - x_wall, hydrostatic the share of rho g_s.x the
  /// field carries (1 for P, 1 - theta for the increment), surface whether the water particle
  /// is on the free surface.
  virtual PressureSample seen(PressureSample water, PressureSample wall, const Vec<Dim>& r,
                              double hydrostatic, bool surface) const = 0;
  /// The boundary particles' P^(n+1) (output, the wall's sensors) and increment dP (read by the
  /// corrector), after the solve and the tension rule; theta the share of P^n in the predictor.
  virtual void set_boundary_pressures(ParticleStore<Dim>& p, std::vector<double>& increment,
                                      const NeighborList& list, const PairData<Dim>& pairs,
                                      double theta) const = 0;
};

/// Boundary particles are PPE unknowns whose rows carry the projection's flux condition,
///   sum_j c_ij (P'_w - P'_j) = rho/dt sum_j V_0 w_ij (v*'_j - v_w) . r_ij over water j
/// (r_ij's normal part across a domain face with normal_flux): the Neumann condition
/// k dP/dn = rho/dt (v* - v_w).n (rho g.n in still water), which extrapolates the pressure into
/// the wall. The flux condition lives in these rows, so the water rows' divergence leaves the
/// walls out: counted there as well, the wall's push doubled (docs/method.md, section 4).
template <int Dim> class FluxRowWallPressure final : public WallPressure<Dim> {
public:
  /// normal_flux: across a domain face the flux's arm is r_ij along the face's normal only.
  FluxRowWallPressure(PeriodicBox<Dim> box, bool normal_flux)
      : box_(box), normal_flux_(normal_flux) {}

  bool boundary_unknowns() const override { return true; }
  bool divergence_counts_walls() const override { return false; }
  double row_source(const WallRow<Dim>& s, std::int64_t i) const override {
    const auto& p = s.particles;
    const int face = flux_face(p.position[i]);
    double rhs = 0.0;
    for (std::int64_t k = s.list.begin(i); k < s.list.end(i); ++k) {
      const auto j = s.list.index[k];
      if (p.type[j] != ParticleType::fluid) continue; // no boundary-boundary couplings
      const double morris = s.laplacian_scale * laplacian_weight(s.pairs, i, k, s.eta2);
      rhs += s.rho0 / s.dt * s.v0 * morris *
             (s.vstar[j] - p.velocity[i]).dot(flux_arm(face, s.pairs.r(i, k)));
    }
    return rhs;
  }
  PressureSample seen(PressureSample, PressureSample wall, const Vec<Dim>&, double,
                      bool) const override {
    return wall; // solved
  }
  void set_boundary_pressures(ParticleStore<Dim>&, std::vector<double>&, const NeighborList&,
                              const PairData<Dim>&, double) const override {}

private:
  // The direction whose domain face a wall particle at x lies across, with normal_flux; -1
  // without it, or for a corner or a solid body inside the domain (they keep r_ij).
  int flux_face(const Vec<Dim>& x) const {
    if (!normal_flux_) return -1;
    int outside = 0, face = -1;
    for (int d = 0; d < Dim; ++d)
      if (x[d] < box_.lo[d] || x[d] > box_.hi[d]) {
        ++outside;
        face = d;
      }
    return outside == 1 ? face : -1;
  }
  // The arm r_ij of the flux term: across a face (flux_face), its projection on the face's
  // normal. Over water on one side only (a front's tip, the water line) the full r_ij reads
  // the velocity along the wall as flux into it, and its pressure held the water against the
  // wall.
  static Vec<Dim> flux_arm(int face, const Vec<Dim>& r) {
    if (face < 0) return r;
    Vec<Dim> arm = Vec<Dim>::Zero();
    arm[face] = r[face];
    return arm;
  }

  PeriodicBox<Dim> box_;
  bool normal_flux_;
};

/// The water's own pressure mirrored onto the wall (Adami et al. 2012, a wall at rest): a water
/// particle i sees a wall neighbor w at P_w = P_i + rho g_s.(x_w - x_i), dP/dn = rho g.n. The
/// walls carry no unknowns: at P'_w = P'_i they add nothing to the Laplacian of P', and the
/// no-penetration condition enters the water rows' divergence with the walls at rest. Their
/// pressure for output is the Shepard mean of the water's mirrored pressures.
template <int Dim> class MirroredWallPressure final : public WallPressure<Dim> {
public:
  /// g_static: gravity along the non-periodic directions, the hydrostatic part.
  MirroredWallPressure(double rho0, Vec<Dim> g_static) : rho0_(rho0), g_static_(g_static) {}

  bool boundary_unknowns() const override { return false; }
  bool divergence_counts_walls() const override { return true; }
  double row_source(const WallRow<Dim>&, std::int64_t) const override {
    return 0.0; // no wall rows
  }
  // A surface particle has no pressure row to hold it off the wall: it sees the wall's
  // pressure extrapolated from the water around (set_boundary_pressures).
  PressureSample seen(PressureSample water, PressureSample wall, const Vec<Dim>& r,
                      double hydrostatic, bool surface) const override {
    return {surface ? wall.pressure : water.pressure - hydrostatic * rho0_ * g_static_.dot(r),
            water.density};
  }
  void set_boundary_pressures(ParticleStore<Dim>& p, std::vector<double>& increment,
                              const NeighborList& list, const PairData<Dim>& pairs,
                              double theta) const override {
    extrapolate(p, p.pressure, list, pairs, 1.0);
    extrapolate(p, increment, list, pairs, 1.0 - theta);
  }

private:
  // P_w = sum_j W_wj (P_j + rho g_s.(x_w - x_j)) / sum_j W_wj over water j, hydrostatic the
  // share of rho g_s.x that P carries; 0 without water in the support.
  void extrapolate(const ParticleStore<Dim>& p, std::vector<double>& P, const NeighborList& list,
                   const PairData<Dim>& pairs, double hydrostatic) const {
    const std::int64_t n = static_cast<std::int64_t>(p.size());
#pragma omp parallel for schedule(static, kParticleChunk)
    for (std::int64_t i = 0; i < n; ++i) {
      if (p.type[i] == ParticleType::fluid) continue;
      double sum = 0.0, weight = 0.0;
      for (std::int64_t k = list.begin(i); k < list.end(i); ++k) {
        const auto j = list.index[k];
        if (p.type[j] != ParticleType::fluid) continue;
        const double w = pairs.w(i, k);
        sum += w * (P[j] + hydrostatic * rho0_ * g_static_.dot(pairs.r(i, k)));
        weight += w;
      }
      P[i] = weight > 0.0 ? sum / weight : 0.0;
    }
  }

  double rho0_;
  Vec<Dim> g_static_;
};

} // namespace seep
