// Pressure Poisson solve on its own: a manufactured pressure
//   P = sin(pi x) sin(pi y) + 0.5 cos(1.3 x + 0.7 y + 0.4)
// on the unit square, regular lattice of nx^2 particles at the cell centres, cubic spline
// kernel h = 1.2 dx (the solver's default, --h-over-dx), Morris eta^2 = 0.01 h^2. Particles
// closer than 2h to the square's edge form a Dirichlet ring holding the exact P (moved to the
// right-hand side); every other particle, whose kernel support is then full, gets the Morris
// row sum_j V w_ij (P_i - P_j) = -lap P(x_i) with a constant volume V, as the solver's PPE
// (assemble_ppe): the matrix is symmetric positive definite. Each backend of ppe_solvers.hpp
// solves it from a zero guess at the scene's default tolerance.
//
// Two volumes: V = 1/n_0 (laplacian=morris, the solver's) and V = 1/(n_0 m2)
// (laplacian=morris_normalised), m2 the lattice sum 1/2 sum_j V w_ij r_x^2 that is 1 in the
// continuum. At fixed h/dx the first carries the constant relative error |1/m2 - 1| (Quinlan
// et al. 2006): second order only down to that floor. The second removes it: second order.
// Errors over the unknown particles: L2 = RMS(P_h - P) / RMS(P), Linf = max|P_h - P| / max|P|.
#include "../common/case_records.hpp"
#include "../common/convergence.hpp"
#include "../common/number_text.hpp"
#include "seep/kernels.hpp"
#include "seep/neighbor_search.hpp"
#include "seep/ppe_solvers.hpp"
#include "seep/scene.hpp"
#include "seep/scene_builder.hpp"
#include "seep/sph_operators.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace {

using seep::MetricRecord;
using seep::verification::number_text;
using Clock = std::chrono::steady_clock;
constexpr double pi = std::numbers::pi;

double exact_p(const seep::Vec<2>& x) {
  return std::sin(pi * x[0]) * std::sin(pi * x[1]) + 0.5 * std::cos(1.3 * x[0] + 0.7 * x[1] + 0.4);
}
double exact_lap(const seep::Vec<2>& x) {
  return -2 * pi * pi * std::sin(pi * x[0]) * std::sin(pi * x[1]) -
         0.5 * (1.3 * 1.3 + 0.7 * 0.7) * std::cos(1.3 * x[0] + 0.7 * x[1] + 0.4);
}

/// n_0 and m2 of the full regular lattice (spacing 1, kernel h = h/dx).
std::pair<double, double> lattice_sums(double h_over_dx) {
  const seep::Kernel<2> kernel(seep::KernelType::cubic_spline, h_over_dx);
  return {seep::lattice_number_density(kernel, 1.0), seep::lattice_laplacian_moment(kernel, 1.0)};
}

struct System {
  seep::SparseMatrix A;
  Eigen::VectorXd b, exact;
  double max_diag = 0;
  long n_particles = 0;
};

System assemble(int nx, double h_over_dx, double volume_factor) {
  const double dx = 1.0 / nx, h = h_over_dx * dx;
  std::vector<seep::Vec<2>> x;
  for (int j = 0; j < nx; ++j)
    for (int i = 0; i < nx; ++i)
      x.emplace_back((i + 0.5) * dx, (j + 0.5) * dx);
  const seep::Kernel<2> kernel(seep::KernelType::cubic_spline, h);
  const seep::PeriodicBox<2> box; // not periodic
  seep::CellListSearch<2> search(kernel.support(), box);
  const auto list = search.build(x);
  seep::PairData<2> pairs;
  pairs.compute(list, x, box, kernel);
  const auto [n0_unit, m2] = lattice_sums(h_over_dx);
  const double n0 = n0_unit / (dx * dx);
  const double V = 1.0 / (n0 * volume_factor);
  const double eta2 = 0.01 * h * h;

  std::vector<int> unknown(x.size(), -1);
  int nu = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double edge = std::min({x[i][0], 1 - x[i][0], x[i][1], 1 - x[i][1]});
    if (edge >= kernel.support()) unknown[i] = nu++;
  }
  System s;
  s.n_particles = static_cast<long>(x.size());
  s.b.resize(nu);
  s.exact.resize(nu);
  std::vector<Eigen::Triplet<double>> t;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const int u = unknown[i];
    if (u < 0) continue;
    double diag = 0, rhs = -exact_lap(x[i]);
    for (std::int64_t k = list.begin(i); k < list.end(i); ++k) {
      const auto j = list.index[k];
      const double w = V * seep::laplacian_weight(pairs, i, k, eta2);
      diag += w;
      if (unknown[j] >= 0)
        t.emplace_back(u, unknown[j], -w);
      else
        rhs += w * exact_p(x[j]); // Dirichlet ring
    }
    t.emplace_back(u, u, diag);
    s.max_diag = std::max(s.max_diag, diag);
    s.b[u] = rhs;
    s.exact[u] = exact_p(x[i]);
  }
  s.A.resize(nu, nu);
  s.A.setFromTriplets(t.begin(), t.end());
  return s;
}

struct Solved {
  Eigen::VectorXd x;
  int iterations = 0;
  double residual = 0, wall_s = 0;
  std::string status = "ok", message;
};

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"Pressure Poisson solve on a manufactured pressure, every backend"};
  const seep::Scene defaults;
  std::vector<int> resolutions{20, 40, 80, 160};
  std::string results = "results", label = "ppe_mms";
  double h_over_dx = 1.2, tolerance = defaults.ppe_tolerance;
  int max_iterations = defaults.ppe_max_iterations;
  app.add_option("--resolutions", resolutions, "Particles per side (>= 3 for an order)");
  app.add_option("--h-over-dx", h_over_dx, "Smoothing length over spacing");
  app.add_option("--tolerance", tolerance, "Relative residual of the iterative backends");
  app.add_option("--max-iterations", max_iterations, "Iteration limit of the iterative backends");
  app.add_option("--results", results, "Folder for metrics.jsonl");
  app.add_option("--case", label, "Case name in the records");
  // Accepted for a uniform command line with operator_case; the PPE case is 2D only.
  std::vector<int> dims{2};
  app.add_option("--dims", dims, "Dimensions (2 only)")->check(CLI::IsMember({2}));
  CLI11_PARSE(app, argc, argv);

  seep::verification::CaseRecords records(results);
  const auto [n0_unit, m2] = lattice_sums(h_over_dx);
  std::vector<std::string> backends;
  for (std::string_view name : seep::choice_names<seep::PpeBackend>())
    backends.emplace_back(name);
  std::vector<std::string> summary;
  const auto t_all = Clock::now();
  for (const auto& [variant, factor] :
       std::vector<std::pair<std::string, double>>{{"morris", 1.0}, {"morris_normalised", m2}}) {
    // errors[backend] over resolutions
    std::map<std::string, std::vector<double>> l2;
    std::vector<double> dxs;
    for (int nx : resolutions) {
      System sys = assemble(nx, h_over_dx, factor);
      const double dx = 1.0 / nx;
      dxs.push_back(dx);
      std::map<std::string, Solved> solved;
      for (const auto& [choice, name] : seep::choices_of<seep::PpeBackend>()) {
        const std::string backend(name);
        Solved s;
        s.x = Eigen::VectorXd::Zero(sys.b.size());
        const auto t0 = Clock::now();
        try {
          auto solver = seep::make_ppe_solver(choice, tolerance, max_iterations);
          const auto rep = solver->solve(sys.A, sys.b, s.x);
          s.iterations = rep.iterations;
          s.residual = rep.residual;
        } catch (const seep::PpeError& e) {
          s.status = "failed";
          s.message = e.what();
        }
        s.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
        MetricRecord r;
        r.suite = "verification";
        r.case_name = label;
        r.variant = "laplacian=" + variant + ",ppe=" + backend + ",nx=" + std::to_string(nx);
        r.dim = 2;
        r.dx = dx;
        r.n_particles = sys.n_particles;
        r.wall_s = s.wall_s;
        r.threads = seep::omp_threads();
        r.status = s.status;
        r.message = s.message;
        const Eigen::VectorXd err = s.x - sys.exact;
        const double e_l2 = err.norm() / sys.exact.norm();
        const double e_inf = err.cwiseAbs().maxCoeff() / sys.exact.cwiseAbs().maxCoeff();
        r.metric = "error_l2_rel";
        if (s.status == "ok") r.value = e_l2;
        records.add(r);
        r.metric = "error_linf_rel";
        if (s.status == "ok") r.value = e_inf;
        records.add(r);
        r.metric = "ppe_iterations";
        if (s.status == "ok") r.value = s.iterations;
        if (s.status == "ok") r.message = "residual " + number_text(s.residual, 3);
        records.add(r);
        if (s.status == "ok") l2[backend].push_back(e_l2);
        char line[200];
        std::snprintf(line, sizeof line, "  %-18s %-9s nx=%4d  L2 %9.3e  Linf %9.3e  it %5d  %.3fs",
                      variant.c_str(), backend.c_str(), nx, s.status == "ok" ? e_l2 : NAN,
                      s.status == "ok" ? e_inf : NAN, s.iterations, s.wall_s);
        summary.push_back(line);
        solved[backend] = std::move(s);
      }
      // Backends against the direct solve. ||x - x*||_2 <= kappa ||r|| / ||b|| ||x*||_2 with
      // the iterative backends' true residual accepted up to 10 tol (ppe_solvers.cpp) and the
      // direct one's up to tol, so ||x_cg - x_direct|| <= 11 tol kappa ||x*||; kappa
      // <= lambda_max / lambda_min with lambda_max <= 2 max A_ii (Gershgorin: rows are
      // diagonally dominant) and lambda_min ~ 2 pi^2 / factor * m2 (the unit square's lowest
      // Dirichlet eigenvalue, below that of the smaller unknown region: kappa is
      // overestimated). Max-norm difference <= 2-norm difference.
      const auto& direct = solved.at("cholmod");
      if (direct.status != "ok") continue;
      const double kappa = 2 * sys.max_diag / (2 * pi * pi * m2 / factor);
      const double pmax = sys.exact.cwiseAbs().maxCoeff();
      const double bound = kappa * 11 * tolerance * direct.x.norm() / pmax;
      for (const auto& backend : backends) {
        if (backend == "cholmod") continue;
        const auto& s = solved.at(backend);
        MetricRecord r;
        r.suite = "verification";
        r.case_name = label;
        r.variant =
            "laplacian=" + variant + ",ppe=" + backend + "-cholmod,nx=" + std::to_string(nx);
        r.dim = 2;
        r.dx = dx;
        r.n_particles = sys.n_particles;
        r.wall_s = s.wall_s + direct.wall_s;
        r.threads = seep::omp_threads();
        // 2-norm: ||x - x*|| / ||x*|| <= 11 tol kappa (rigorous up to the kappa estimate).
        r.metric = "backend_diff_l2_rel";
        r.tolerance = kappa * 11 * tolerance;
        r.message = "bound 11*tol*kappa, kappa <= " + number_text(kappa, 3);
        if (s.status == "ok")
          r.value = (s.x - direct.x).norm() / direct.x.norm();
        else
          r.status = "failed";
        records.add(r);
        // Max norm relative to max|P|: <= ||x - x*||_2 / max|P| <= the 2-norm bound times
        // ||x*||_2 / max|P| (up to sqrt(n)): rigorous but loose.
        r.metric = "backend_diff_max_rel";
        r.tolerance = bound;
        r.message = "bound 11*tol*kappa*|P|_2/max|P|, kappa <= " + number_text(kappa, 3);
        if (s.status == "ok") r.value = (s.x - direct.x).cwiseAbs().maxCoeff() / pmax;
        records.add(r);
      }
    }
    for (const auto& backend : backends) {
      MetricRecord r;
      r.suite = "verification";
      r.case_name = label;
      r.variant = "laplacian=" + variant + ",ppe=" + backend + ",order";
      r.dim = 2;
      r.dx = dxs.back();
      r.threads = seep::omp_threads();
      const bool normalised = variant == "morris_normalised";
      // Normalised: the Morris row is second order on a regular lattice (odd moments vanish by
      // symmetry, the second moment is exact): 2 - 0.3. Plain: O(h^2) down to |1/m2 - 1|.
      // Least squares over the finest three resolutions, as operator_case.
      const std::size_t first = dxs.size() >= 3 ? dxs.size() - 3 : 0;
      const std::vector<double> steps(dxs.begin() + first, dxs.end());
      std::vector<double> errs;
      if (l2[backend].size() == dxs.size())
        errs.assign(l2[backend].begin() + first, l2[backend].end());
      r = seep::verification::observed_order_record(r, "observed_order_l2", steps, errs,
                                                    steps.size(), 2.0 - 0.3);
      if (l2[backend].size() == dxs.size()) {
        std::ostringstream all;
        for (double p : seep::verification::pairwise_orders(dxs, l2[backend]))
          all << number_text(p, 3) << " ";
        r.message = "pairwise (all) " + all.str();
      }
      if (!normalised) {
        r.tolerance.reset();
        r.message += "; O(h^2) down to the lattice-moment floor |1/m2 - 1| = " +
                     number_text(std::abs(1 / m2 - 1), 3) + " (fixed h/dx), not judged";
      }
      records.add(r);
      char line[200];
      std::snprintf(line, sizeof line, "  %-18s %-9s order %.2f  (%s)", variant.c_str(),
                    backend.c_str(), r.value ? *r.value : NAN,
                    normalised ? ">= 1.7" : "recorded; floor |1/m2-1|");
      summary.push_back(line);
    }
  }
  std::printf("m2 = %.6f (lattice second moment, h/dx = %g), floor |1/m2 - 1| = %.3e\n", m2,
              h_over_dx, std::abs(1 / m2 - 1));
  for (const auto& line : summary)
    std::printf("%s\n", line.c_str());
  std::printf("total %.2f s\n", std::chrono::duration<double>(Clock::now() - t_all).count());
  return records.finish();
}
