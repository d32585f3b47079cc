// WallMirror: the water mirrored across a walled face, in a box periodic along the face.
#include "seep/free_surface_detection.hpp"
#include "seep/neighbor_search.hpp"
#include "seep/particles.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <vector>

namespace {

// A water lattice on a walled floor, periodic along it: every particle of a row has the same
// support, images included, so the mirror must give each the same images. Before the images
// were taken from the neighbor's minimum image, a particle beside the periodic seam lost the
// images of its neighbors across it, and the shifting's grad C pushed the floor row of the 3D
// Kasama slab through the floor (diverged at t = 0.11 s).
TEST(WallMirror, PeriodicNeighborsAreMirroredFromTheirImageBesideTheParticle) {
  const double dx = 0.1, reach = 2.4 * dx;
  const int columns = 12, rows = 4;
  seep::PeriodicBox<2> box;
  box.periodic = {true, false};
  box.lo = {0.0, 0.0};
  box.hi = {columns * dx, 1.0};
  seep::WallFaces<2> faces;
  faces.lo = box.lo;
  faces.hi = box.hi;
  faces.walled[1][0] = true; // the floor
  seep::ParticleStore<2> p;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < columns; ++i)
      p.add({(i + 0.5) * dx, (j + 0.5) * dx}, seep::ParticleType::fluid, 1.0);
  seep::CellListSearch<2> search(reach, box);
  const auto list = search.build(p.position);
  const seep::WallMirror<2> mirror(faces, reach, box);

  for (int j = 0; j < rows; ++j) {
    std::vector<std::size_t> images(columns, 0);
    std::vector<double> normal(columns, 0.0); // sum of the images' r . n (n up)
    for (int i = 0; i < columns; ++i) {
      const auto k = static_cast<std::int64_t>(j * columns + i);
      mirror.visit(
          p, list, k, [](std::int64_t) {},
          [&](std::int64_t, const seep::Vec<2>& r, double) {
            ++images[i];
            normal[i] += r[1];
          });
    }
    if (j == 0) {
      EXPECT_GT(images[0], 0u) << "the floor row has images";
    }
    for (int i = 1; i < columns; ++i) {
      EXPECT_EQ(images[i], images[0]) << "row " << j << ", column " << i;
      EXPECT_NEAR(normal[i], normal[0], 1e-12) << "row " << j << ", column " << i;
    }
  }
}

} // namespace
