// ParticleStore: structure of arrays, one array per field, dimension a template parameter.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace seep {

template <int Dim> using Vec = Eigen::Matrix<double, Dim, 1>;
template <int Dim> using Mat = Eigen::Matrix<double, Dim, Dim>;

/// What a particle is. Wall: first boundary layer; dummy: further layers completing the kernel
/// support. Both carry pressure in the PPE (extrapolation rows, see docs/method.md).
enum class ParticleType : std::int8_t { fluid = 0, wall = 1, dummy = 2 };

inline bool is_boundary(ParticleType t) {
  return t != ParticleType::fluid;
}

/// The chunk in which OpenMP deals the loops over particles (or PPE rows) to threads. The
/// boundary particles are stored after the water and do less or other work, so contiguous
/// halves left one thread idle through much of each loop (in 3D at 40k, 18% of the second
/// thread's time); chunks of this size deal water and walls to both threads alike, and keep
/// each thread's reads contiguous. Per-particle work only: every result is the same.
inline constexpr int kParticleChunk = 256;

template <int Dim> struct ParticleStore {
  std::vector<Vec<Dim>> position;
  std::vector<Vec<Dim>> velocity; // Darcy velocity v_D (equals v in open water)
  std::vector<double> pressure;
  std::vector<double> density; // summation density <rho_i>
  std::vector<double> mass;
  std::vector<double> porosity; // eps, 1 in open water
  std::vector<ParticleType> type;
  // Names the numbering: changes whenever an index stops naming the same particle (erase), so
  // that what is kept per particle across steps (the PPE's AMG hierarchy) is not mismatched.
  std::uint64_t layout = 0;

  std::size_t size() const { return position.size(); }

  void add(const Vec<Dim>& x, ParticleType t, double m, double eps = 1.0) {
    position.push_back(x);
    velocity.push_back(Vec<Dim>::Zero());
    pressure.push_back(0.0);
    density.push_back(0.0);
    mass.push_back(m);
    porosity.push_back(eps);
    type.push_back(t);
  }

  void reserve(std::size_t n) {
    position.reserve(n);
    velocity.reserve(n);
    pressure.reserve(n);
    density.reserve(n);
    mass.reserve(n);
    porosity.reserve(n);
    type.reserve(n);
  }

  /// Removes the particles with drop[i] set, keeping the others in order.
  void erase(const std::vector<std::uint8_t>& drop) {
    std::size_t m = 0;
    for (std::size_t i = 0; i < size(); ++i) {
      if (drop[i]) continue;
      position[m] = position[i];
      velocity[m] = velocity[i];
      pressure[m] = pressure[i];
      density[m] = density[i];
      mass[m] = mass[i];
      porosity[m] = porosity[i];
      type[m] = type[i];
      ++m;
    }
    position.resize(m);
    velocity.resize(m);
    pressure.resize(m);
    density.resize(m);
    mass.resize(m);
    porosity.resize(m);
    type.resize(m);
    if (m < drop.size()) ++layout;
  }

  std::size_t count(ParticleType t) const {
    std::size_t c = 0;
    for (auto ti : type)
      c += (ti == t);
    return c;
  }
};

} // namespace seep
