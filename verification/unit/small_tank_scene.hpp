// The small still-water tank of the unit tests: 0.4 m wide, water 0.2 m deep at dx = 2 cm,
// walls left, right and below, gravity down; tests change what they probe from there.
#pragma once

#include "seep/scene.hpp"

namespace seep::test {

inline Scene small_tank() {
  Scene s;
  s.name = "small_tank";
  s.dim = 2;
  s.domain_lo = {0.0, 0.0};
  s.domain_hi = {0.4, 0.3};
  s.periodic = {false, false};
  s.dx = 0.02;
  Region water;
  water.lo = {0.0, 0.0};
  water.hi = {0.4, 0.2};
  s.fluid = {water};
  s.wall_faces = {"x-", "x+", "y-"};
  s.gravity = {0.0, -9.81};
  s.t_end = 0.01;
  return s;
}

} // namespace seep::test
