// The particle store written as one snapshot of a run file (RunFile::write_snapshot), in the
// layout that ParaView (through the XDMF), reports/snapshot.py and the report read: the flat
// arrays of SnapshotView, kept between snapshots so that each write reuses them.
#pragma once

#include "seep/particles.hpp"
#include "seep/run_file.hpp"

#include <cstdint>
#include <vector>

namespace seep {

template <int Dim> class ParticleSnapshot {
public:
  void write(RunFile& file, const ParticleStore<Dim>& p, long step, double t) {
    const std::size_t n = p.size();
    x_.resize(n * Dim);
    v_.resize(n * Dim);
    type_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      for (int d = 0; d < Dim; ++d) {
        x_[i * Dim + d] = p.position[i][d];
        v_[i * Dim + d] = p.velocity[i][d];
      }
      type_[i] = static_cast<std::int8_t>(p.type[i]);
    }
    file.write_snapshot({static_cast<int>(step), t, Dim, x_, v_, p.pressure, p.density, type_});
  }

private:
  std::vector<double> x_, v_;
  std::vector<std::int8_t> type_;
};

} // namespace seep
