#include "seep/reference/convergence_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

namespace seep::reference {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<int> subdivisions_of(const std::vector<double>& spacings) {
  if (spacings.empty()) throw InputError("grids.spacings: give at least one spacing");
  std::vector<int> n;
  for (std::size_t k = 0; k < spacings.size(); ++k) {
    if (!(spacings[k] > 0.0)) throw InputError("grids.spacings: spacings must be > 0");
    if (k > 0 && !(spacings[k] < spacings[k - 1]))
      throw InputError("grids.spacings: spacings must decrease (coarsest first)");
    const double ratio = spacings[0] / spacings[k];
    const long rounded = std::lround(ratio);
    if (std::abs(ratio - static_cast<double>(rounded)) > 1e-9 * ratio)
      throw InputError("grids.spacings: " + std::to_string(spacings[k]) +
                       " does not divide the coarsest spacing " + std::to_string(spacings[0]) +
                       " a whole number of times (the grids are nested subdivisions of it)");
    n.push_back(static_cast<int>(rounded));
  }
  return n;
}

GradientSummary summarise_gradient(const TriangleMesh& mesh, const SeepageSolution& sol,
                                   double exclusion_radius,
                                   std::optional<double> critical_gradient) {
  GradientSummary s;
  double area = 0.0, critical_area = 0.0;
  s.critical_area_near.assign(mesh.condition_switch_points.size(), 0.0);
  for (std::size_t e = 0; e < mesh.triangles.size(); ++e) {
    const auto& t = mesh.triangles[e];
    const Point centroid = (mesh.nodes[t[0]] + mesh.nodes[t[1]] + mesh.nodes[t[2]]) / 3.0;
    const double g = sol.element_gradient[e].norm();
    area += sol.element_area[e];
    if (critical_gradient && g > *critical_gradient) {
      critical_area += sol.element_area[e];
      std::size_t nearest = 0;
      double distance = 1e300;
      for (std::size_t k = 0; k < mesh.condition_switch_points.size(); ++k) {
        const double d = (centroid - mesh.condition_switch_points[k]).norm();
        if (d < distance) {
          distance = d;
          nearest = k;
        }
      }
      if (!s.critical_area_near.empty()) s.critical_area_near[nearest] += sol.element_area[e];
      s.critical_max_distance = std::max(s.critical_max_distance, distance);
    }
    if (g > s.max) {
      s.max = g;
      s.max_at = centroid;
    }
    bool outside = true;
    for (const Point& p : mesh.condition_switch_points)
      outside = outside && (centroid - p).norm() > exclusion_radius;
    if (outside && g > s.max_outside) {
      s.max_outside = g;
      s.max_outside_at = centroid;
    }
  }
  if (critical_gradient) s.critical_area_fraction = critical_area / area;
  return s;
}

nlohmann::ordered_json optional_json(const std::optional<double>& v) {
  return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json point_json(const Point& p) {
  return {p.x(), p.y()};
}

nlohmann::ordered_json gci_json(const GciEstimate& g) {
  nlohmann::ordered_json j;
  j["status"] = g.status;
  j["finest"] = g.finest;
  j["medium"] = g.medium;
  j["coarse"] = g.coarse;
  j["r21"] = g.r21;
  j["r32"] = g.r32;
  j["order"] = optional_json(g.order);
  j["extrapolated"] = optional_json(g.extrapolated);
  j["gci_fine_abs"] = optional_json(g.gci_fine_abs);
  j["gci_fine_rel"] = optional_json(g.gci_fine_rel);
  j["gci_coarse_rel"] = optional_json(g.gci_coarse_rel);
  j["approximate_error_rel"] = optional_json(g.approximate_error_rel);
  j["extrapolated_error_rel"] = optional_json(g.extrapolated_error_rel);
  j["asymptotic_ratio"] = optional_json(g.asymptotic_ratio);
  j["asymptotic_ratio_formal_order"] = optional_json(g.asymptotic_ratio_formal);
  return j;
}

} // namespace

ConvergenceStudy run_convergence_study(const SeepageProblem& problem,
                                       const StudySettings& settings) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<int> subdivision = subdivisions_of(settings.spacings);
  ConvergenceStudy study;
  study.problem_name = problem.name;
  study.material = with_named_coefficients(problem.material);
  const ForchheimerLaw law(study.material);
  study.a = law.a();
  study.b = law.b();
  study.darcy_conductivity = law.darcy_conductivity();
  if (study.material.specific_gravity)
    study.critical_gradient =
        critical_gradient(*study.material.specific_gravity, study.material.porosity);
  study.query_points = problem.query_points;
  study.settings = settings;

  const TriangleMesh base = build_base_mesh(problem, settings.spacings[0]);
  study.condition_switch_points = base.condition_switch_points;
  for (std::size_t k = 0; k < subdivision.size(); ++k) {
    const auto tk = std::chrono::steady_clock::now();
    const TriangleMesh mesh = subdivision[k] == 1 ? base : subdivide(base, subdivision[k]);
    const SeepageSolution sol = solve_seepage(problem, mesh, settings.solver);
    GridResult g;
    g.spacing = settings.spacings[k];
    g.subdivision = subdivision[k];
    g.nodes = static_cast<int>(mesh.nodes.size());
    g.triangles = static_cast<int>(mesh.triangles.size());
    g.quality = mesh_quality(mesh);
    g.iterations = sol.iterations;
    g.damped_steps = sol.damped_steps;
    g.last_update = sol.updates.empty() ? 0.0 : sol.updates.back();
    g.head_scale = sol.head_scale;
    g.residual = sol.residual;
    g.outflow = sol.outflow;
    g.balance = sol.balance;
    g.source_total = sol.source_total;
    g.flux_magnitude = sol.flux_magnitude;
    for (int node : mesh.query_nodes) {
      g.query_head.push_back(sol.head[node]);
      g.query_gradient.push_back(sol.node_gradient[static_cast<std::size_t>(node)]);
    }
    g.gradient =
        summarise_gradient(mesh, sol, settings.singular_exclusion_radius, study.critical_gradient);
    g.wall_s = seconds_since(tk);
    study.grids.push_back(std::move(g));
  }

  const auto add = [&](std::string kind, std::string name, auto value_of, double noise) {
    QuantityConvergence q;
    q.kind = std::move(kind);
    q.name = std::move(name);
    for (const GridResult& g : study.grids)
      q.values.push_back(value_of(g));
    for (std::size_t k = 0; k + 2 < study.grids.size(); ++k)
      q.triplets.push_back(three_grid_gci(study.grids[k + 2].spacing, study.grids[k + 1].spacing,
                                          study.grids[k].spacing, q.values[k + 2], q.values[k + 1],
                                          q.values[k], noise));
    study.quantities.push_back(std::move(q));
  };
  // Differences within the solver's tolerance are noise, not discretisation error.
  const double head_noise = 10.0 * settings.solver.tolerance * study.grids.back().head_scale;
  for (std::size_t i = 0; i < problem.query_points.size(); ++i) {
    add(
        "head", problem.query_points[i].name, [i](const GridResult& g) { return g.query_head[i]; },
        head_noise);
    add(
        "gradient", problem.query_points[i].name,
        [i](const GridResult& g) { return g.query_gradient[i].norm(); },
        head_noise / study.grids.back().spacing);
  }
  for (std::size_t b = 0; b < study.grids.back().outflow.size(); ++b) {
    double flux_scale = 0.0;
    for (const auto& f : study.grids.back().outflow)
      flux_scale += std::abs(f.outflow);
    add(
        "outflow", study.grids.back().outflow[b].name,
        [b](const GridResult& g) { return g.outflow[b].outflow; }, 1e-9 * flux_scale);
  }
  add(
      "max_gradient_outside", "", [](const GridResult& g) { return g.gradient.max_outside; }, 0.0);
  if (study.critical_gradient)
    add(
        "critical_area_fraction", "",
        [](const GridResult& g) { return *g.gradient.critical_area_fraction; }, 0.0);
  study.wall_s = seconds_since(t0);
  return study;
}

const QuantityConvergence* find_quantity(const ConvergenceStudy& study, const std::string& kind,
                                         const std::string& name) {
  for (const auto& q : study.quantities)
    if (q.kind == kind && q.name == name) return &q;
  return nullptr;
}

nlohmann::ordered_json to_json(const ConvergenceStudy& s) {
  nlohmann::ordered_json j;
  j["problem"] = s.problem_name;
  auto& m = j["material"];
  m["porosity"] = s.material.porosity;
  m["d50"] = s.material.d50;
  m["law"] = s.material.drag_law;
  m["alpha_c"] = s.material.alpha_c;
  m["beta_c"] = s.material.beta_c;
  m["nu"] = s.material.nu;
  m["g"] = s.material.g;
  m["a"] = s.a;
  m["b"] = s.b;
  m["darcy_conductivity"] = s.darcy_conductivity;
  m["critical_gradient"] = optional_json(s.critical_gradient);
  auto& solver = j["solver"];
  solver["method"] = to_string(s.settings.solver.method);
  solver["tolerance"] = s.settings.solver.tolerance;
  solver["tolerance_meaning"] = "largest head update / head_scale, with a full step";
  solver["max_iterations"] = s.settings.solver.max_iterations;
  j["singular_points"] = nlohmann::ordered_json::array();
  for (const Point& p : s.condition_switch_points)
    j["singular_points"].push_back(point_json(p));
  j["singular_exclusion_radius"] = s.settings.singular_exclusion_radius;

  j["grids"] = nlohmann::ordered_json::array();
  for (const GridResult& g : s.grids) {
    nlohmann::ordered_json gj;
    gj["spacing"] = g.spacing;
    gj["subdivision"] = g.subdivision;
    gj["nodes"] = g.nodes;
    gj["triangles"] = g.triangles;
    gj["min_angle_deg"] = g.quality.min_angle_deg;
    gj["max_angle_deg"] = g.quality.max_angle_deg;
    gj["area"] = g.quality.area;
    gj["iterations"] = g.iterations;
    gj["damped_steps"] = g.damped_steps;
    gj["last_update"] = g.last_update;
    gj["head_scale"] = g.head_scale;
    gj["residual"] = g.residual;
    gj["wall_s"] = g.wall_s;
    for (const auto& f : g.outflow)
      gj["outflow"][f.name] = f.outflow;
    gj["source_total"] = g.source_total;
    gj["balance"] = g.balance;
    gj["flux_magnitude"] = g.flux_magnitude;
    gj["query"] = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < s.query_points.size(); ++i) {
      nlohmann::ordered_json q;
      q["name"] = s.query_points[i].name;
      q["position"] = point_json(s.query_points[i].position);
      q["head"] = g.query_head[i];
      q["gradient"] = point_json(g.query_gradient[i]);
      q["gradient_magnitude"] = g.query_gradient[i].norm();
      gj["query"].push_back(q);
    }
    auto& gr = gj["gradient"];
    gr["max"] = g.gradient.max;
    gr["max_at"] = point_json(g.gradient.max_at);
    gr["max_outside_singular"] = g.gradient.max_outside;
    gr["max_outside_singular_at"] = point_json(g.gradient.max_outside_at);
    gr["critical_area_fraction"] = optional_json(g.gradient.critical_area_fraction);
    gr["critical_area_near_singular_points"] = g.gradient.critical_area_near;
    gr["critical_max_distance_from_singular_points"] = g.gradient.critical_max_distance;
    j["grids"].push_back(gj);
  }

  j["convergence"] = nlohmann::ordered_json::array();
  for (const QuantityConvergence& q : s.quantities) {
    nlohmann::ordered_json qj;
    qj["kind"] = q.kind;
    qj["name"] = q.name;
    qj["values"] = q.values;
    qj["gci"] = q.triplets.empty() ? nlohmann::ordered_json(nullptr) : gci_json(q.triplets.back());
    qj["gci_by_triplet"] = nlohmann::ordered_json::array();
    for (const auto& t : q.triplets)
      qj["gci_by_triplet"].push_back(gci_json(t));
    j["convergence"].push_back(qj);
  }
  j["wall_s"] = s.wall_s;
  return j;
}

} // namespace seep::reference
