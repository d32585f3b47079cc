// Problems shared by the tests: the mound trapezoid and a rectangle, with given conditions.
#pragma once

#include "seep/reference/seepage_problem.hpp"

#include <utility>

namespace seep::reference::testing {

inline PorousMaterial kasama_material() {
  PorousMaterial m;
  m.porosity = 0.45;
  m.d50 = 0.010;
  m.drag_law = "irmay";
  m.specific_gravity = 2.03;
  return with_named_coefficients(m);
}

/// The pure Darcy law (beta_c = 0) with the Kasama material's linear coefficient.
inline PorousMaterial darcy_material() {
  PorousMaterial m = kasama_material();
  m.drag_law = "custom";
  m.alpha_c = 100.0;
  m.beta_c = 0.0;
  return with_named_coefficients(m);
}

/// The Kasama-type mound with its conditions (sea head dh on the sea-side slope and crest
/// x < 1.30, caisson base no flow, harbour head 0, floor no flow).
inline SeepageProblem kasama_mound(double dh) {
  SeepageProblem p;
  p.name = "kasama_mound";
  p.vertices = {{0.90, 0.0}, {2.10, 0.0}, {1.80, 0.15}, {1.20, 0.15}};
  p.edges.resize(4);
  p.edges[0].segments = {BoundaryCondition::no_flow("floor")};
  p.edges[1].segments = {BoundaryCondition::constant_head("harbour", 0.0)};
  p.edges[2].split_points = {{1.70, 0.15}, {1.30, 0.15}};
  p.edges[2].segments = {BoundaryCondition::constant_head("harbour", 0.0),
                         BoundaryCondition::no_flow("caisson_base"),
                         BoundaryCondition::constant_head("sea", dh)};
  p.edges[3].segments = {BoundaryCondition::constant_head("sea", dh)};
  p.material = kasama_material();
  return p;
}

/// The mound trapezoid with the head given by a field on every edge but the floor, where
/// the condition is no flow if floor_no_flow (the field must then have dh/dz = 0 at z = 0).
inline SeepageProblem trapezoid_with_head(ScalarField head, bool floor_no_flow) {
  SeepageProblem p;
  p.name = "trapezoid";
  p.vertices = {{0.90, 0.0}, {2.10, 0.0}, {1.80, 0.15}, {1.20, 0.15}};
  p.edges.resize(4);
  const BoundaryCondition dirichlet{BoundaryType::head, "head", std::move(head)};
  p.edges[0].segments = {floor_no_flow ? BoundaryCondition::no_flow("floor") : dirichlet};
  for (int e = 1; e < 4; ++e)
    p.edges[e].segments = {dirichlet};
  p.material = kasama_material();
  return p;
}

/// Rectangle [0, length] x [0, height]: head h_left at x = 0, h_right at x = length, no flow
/// on the bottom and top (each split in two, so that split no-flow pieces are exercised).
inline SeepageProblem column(double length, double height, double h_left, double h_right) {
  SeepageProblem p;
  p.name = "column";
  p.vertices = {{0.0, 0.0}, {length, 0.0}, {length, height}, {0.0, height}};
  p.edges.resize(4);
  p.edges[0].split_points = {{0.37 * length, 0.0}};
  p.edges[0].segments = {BoundaryCondition::no_flow("bottom"),
                         BoundaryCondition::no_flow("bottom")};
  p.edges[1].segments = {BoundaryCondition::constant_head("right", h_right)};
  p.edges[2].split_points = {{0.5 * length, height}};
  p.edges[2].segments = {BoundaryCondition::no_flow("top"), BoundaryCondition::no_flow("top")};
  p.edges[3].segments = {BoundaryCondition::constant_head("left", h_left)};
  p.material = kasama_material();
  return p;
}

} // namespace seep::reference::testing
