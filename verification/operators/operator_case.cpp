// SPH operators on manufactured fields: gradient (difference, corrected difference, symmetric),
// divergence (plain and corrected) and Laplacian (Morris, least squares) of smooth periodic
// fields, in 2D and 3D, on regular lattices and on lattices perturbed by 10% and 25% of dx.
//
// Setup: the unit box [0, 1)^Dim, periodic in every direction, nx^Dim particles at the cell
// centres, so every particle is interior (full kernel support, no edge to exclude). Perturbed
// lattices move every coordinate by a*dx*(2u - 1), u uniform in (0, 1) from std::mt19937 with a
// fixed seed per (dim, a, nx) (--seed), a = 0.10 or 0.25 (uniform in a box of half-width a dx).
// Cubic spline kernel, h = 1.2 dx (the solver's default, --h-over-dx), support 2h.
// Volumes V_j = 1/n_j from summation density, as the solver (on the regular periodic lattice
// this is the lattice volume 1/n_0 to round-off); Morris eta^2 = 0.01 h^2 as the solver.
// Fields (k = 2 pi): f = prod_d sin(k x_d) for gradient and Laplacian,
// v_d = sin(k x_d) prod_{e != d} cos(k x_e) for divergence.
// Errors over all particles: L2 = RMS |op - exact| / RMS |exact|, Linf = max |op - exact| /
// max |exact|. Observed order: least-squares slope over the finest three resolutions.
#include "../common/case_records.hpp"
#include "../common/convergence.hpp"
#include "../common/number_text.hpp"
#include "seep/kernels.hpp"
#include "seep/neighbor_search.hpp"
#include "seep/sph_operators.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

using seep::MetricRecord;
using seep::verification::number_text;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

enum class Op {
  gradient_difference,
  gradient_corrected,
  gradient_symmetric,
  divergence,
  divergence_corrected,
  laplacian_morris,
  laplacian_lsq
};
constexpr Op all_ops[] = {Op::gradient_difference, Op::gradient_corrected,   Op::gradient_symmetric,
                          Op::divergence,          Op::divergence_corrected, Op::laplacian_morris,
                          Op::laplacian_lsq};

const char* op_name(Op op) {
  switch (op) {
  case Op::gradient_difference:
    return "gradient_difference";
  case Op::gradient_corrected:
    return "gradient_corrected";
  case Op::gradient_symmetric:
    return "gradient_symmetric";
  case Op::divergence:
    return "divergence";
  case Op::divergence_corrected:
    return "divergence_corrected";
  case Op::laplacian_morris:
    return "laplacian_morris";
  case Op::laplacian_lsq:
    return "laplacian_lsq";
  }
  return "?";
}

bool corrected(Op op) {
  return op == Op::gradient_corrected || op == Op::divergence_corrected || op == Op::laplacian_lsq;
}

/// Expected observed order (L2, finest three resolutions) and how it is judged. Tolerance =
/// the method's order - 0.3 for convergent forms; "<= 0.5" for forms known not to converge.
struct Expectation {
  std::string comparison; // ">=", "<=", or "" (recorded only)
  double tolerance = 0.0;
  std::string why;
};

Expectation expectation(Op op, bool perturbed) {
  if (!perturbed) {
    // Regular lattice: odd moments vanish by symmetry, so the consistent forms are second order.
    if (corrected(op))
      return {">=", 2.0 - 0.3,
              "2nd order on a symmetric lattice: exact to linear (gradient, divergence) or "
              "quadratic (lsq) fields, the next even term is O(h^2)"};
    // Uncorrected forms at fixed h/dx: O(h^2) down to a floor |1 - m| (m the lattice sum that
    // is 1 in the continuum, Quinlan et al. 2006), which does not shrink with dx.
    return {"", 0.0, "O(h^2) down to the lattice-moment floor |1 - m| (fixed h/dx), then 0"};
  }
  switch (op) {
  case Op::gradient_difference:
  case Op::divergence:
    // Zeroth-moment error sum_j V_j grad W_ij (x_j - x_i)^T - I = O(disorder), fixed in dx.
    return {"<=", 0.5, "stalls: the first-moment matrix deviates from I by O(disorder)"};
  case Op::gradient_symmetric:
    // sum_j V_j grad W_ij != 0 on disorder: f_i times O(disorder / h), grows as dx -> 0.
    return {"<=", 0.5, "does not converge: constants are not reproduced, error O(disorder/h)"};
  case Op::laplacian_morris:
    // First-moment error sum_j V_j w_ij (x_j - x_i) = O(disorder / h): grows as dx -> 0.
    return {"<=", 0.5, "does not converge: odd moments O(disorder/h) on disordered particles"};
  case Op::gradient_corrected:
  case Op::divergence_corrected:
    // Exact to linear fields; the quadratic remainder through disordered odd moments is O(h).
    return {">=", 1.0 - 0.3, "1st order: exact to linear fields, quadratic remainder O(h)"};
  case Op::laplacian_lsq:
    // Exact to quadratics; the cubic remainder divided by h^2 (second derivative) is O(h).
    return {">=", 1.0 - 0.3, "1st order: exact to quadratic fields, cubic remainder O(h)"};
  }
  return {};
}

/// Lattice sums of a full regular lattice (spacing dx, volume 1/n_0) that are 1 in the
/// continuum: m1 for the difference gradient and divergence, m2 for the Morris Laplacian.
template <int Dim>
std::pair<double, double> lattice_moments(const seep::Kernel<Dim>& kernel, double dx, double eta2) {
  const int m = static_cast<int>(std::ceil(kernel.support() / dx)) + 1;
  double n0 = 0.0, s1 = 0.0, s2 = 0.0;
  std::array<int, Dim> k;
  k.fill(-m);
  while (true) {
    seep::Vec<Dim> r;
    for (int d = 0; d < Dim; ++d)
      r[d] = k[d] * dx;
    const double d = r.norm();
    n0 += kernel.value(d);
    if (d > 0) {
      const double dw = kernel.derivative(d);
      s1 -= dw * r[0] * r[0] / d;                             // -sum dW/dx r_x
      s2 += -2.0 * d * dw / (d * d + eta2) * r[0] * r[0] / 2; // 1/2 sum w_ij r_x^2
    }
    int e = 0;
    while (e < Dim && ++k[e] > m)
      k[e++] = -m;
    if (e == Dim) break;
  }
  return {s1 / n0, s2 / n0};
}

struct Errors {
  double l2 = std::numeric_limits<double>::quiet_NaN();
  double linf = std::numeric_limits<double>::quiet_NaN();
  double wall_s = 0.0;
};

/// Accumulates |op - exact| and |exact| over particles.
struct ErrorSum {
  double e2 = 0, x2 = 0, emax = 0, xmax = 0;
  bool finite = true;
  void add(double err, double exact) {
    if (!std::isfinite(err)) finite = false;
    e2 += err * err;
    x2 += exact * exact;
    emax = std::max(emax, err);
    xmax = std::max(xmax, exact);
  }
  Errors result(double wall) const {
    Errors e;
    e.wall_s = wall;
    if (finite) {
      e.l2 = std::sqrt(e2 / x2);
      e.linf = emax / xmax;
    }
    return e;
  }
};

struct LatticeRun {
  long n_particles = 0;
  double setup_s = 0.0;       // neighbor search, pair data, summation density
  std::vector<Errors> errors; // by op, in all_ops order
};

template <int Dim>
LatticeRun run_lattice(int nx, double amplitude, double h_over_dx, unsigned seed) {
  constexpr double k = 2.0 * std::numbers::pi;
  const double dx = 1.0 / nx;
  const auto t0 = Clock::now();
  seep::PeriodicBox<Dim> box;
  box.periodic.fill(true);
  box.lo = seep::Vec<Dim>::Zero();
  box.hi = seep::Vec<Dim>::Ones();
  std::mt19937 gen(seed);
  std::vector<seep::Vec<Dim>> x;
  std::array<int, Dim> c{};
  while (true) {
    seep::Vec<Dim> p;
    for (int d = 0; d < Dim; ++d) {
      const double u = (gen() + 0.5) / 4294967296.0; // uniform in (0, 1), portable
      p[d] = (c[d] + 0.5 + amplitude * (2.0 * u - 1.0)) * dx;
    }
    box.wrap(p);
    x.push_back(p);
    int d = 0;
    while (d < Dim && ++c[d] >= nx)
      c[d++] = 0;
    if (d == Dim) break;
  }
  const seep::Kernel<Dim> kernel(seep::KernelType::cubic_spline, h_over_dx * dx);
  seep::CellListSearch<Dim> search(kernel.support(), box);
  const auto list = search.build(x);
  seep::PairData<Dim> pairs;
  pairs.compute(list, x, box, kernel);
  const auto n = seep::number_density(list, pairs, kernel);
  const std::size_t np = x.size();
  std::vector<double> volume(np), mass(np), rho(np);
  const double n_mean = [&] {
    double s = 0;
    for (double v : n)
      s += v;
    return s / static_cast<double>(np);
  }();
  for (std::size_t i = 0; i < np; ++i) {
    volume[i] = 1.0 / n[i];
    mass[i] = 1.0 / n_mean; // rho_0 = 1: V_j = m_j / rho_j = 1 / n_j
    rho[i] = mass[i] * n[i];
  }

  // Manufactured fields and their exact operators at the particles.
  std::vector<double> f(np), lap_exact(np), div_exact(np);
  std::vector<seep::Vec<Dim>> grad_exact(np), v(np);
  for (std::size_t i = 0; i < np; ++i) {
    seep::Vec<Dim> s, co;
    for (int d = 0; d < Dim; ++d) {
      s[d] = std::sin(k * x[i][d]);
      co[d] = std::cos(k * x[i][d]);
    }
    f[i] = s.prod();
    lap_exact[i] = -Dim * k * k * f[i];
    div_exact[i] = Dim * k * co.prod();
    for (int d = 0; d < Dim; ++d) {
      double g = k * co[d], w = s[d];
      for (int e = 0; e < Dim; ++e)
        if (e != d) g *= s[e], w *= co[e];
      grad_exact[i][d] = g;
      v[i][d] = w;
    }
  }
  LatticeRun run;
  run.n_particles = static_cast<long>(np);
  run.setup_s = seconds_since(t0);

  const std::span<const double> F(f), Vol(volume);
  const std::span<const seep::Vec<Dim>> Vv(v);
  const double eta2 = 0.01 * kernel.h() * kernel.h();
  for (Op op : all_ops) {
    const auto t1 = Clock::now();
    ErrorSum sum;
    std::vector<seep::Mat<Dim>> L;
    std::vector<double> lsq;
    if (op == Op::gradient_corrected || op == Op::divergence_corrected)
      L = seep::gradient_correction(list, pairs, Vol);
    if (op == Op::laplacian_lsq) lsq = seep::least_squares_laplacian_weights(list, pairs);
    for (std::size_t i = 0; i < np; ++i) {
      const auto i64 = static_cast<std::int64_t>(i);
      switch (op) {
      case Op::gradient_difference:
      case Op::gradient_corrected:
      case Op::gradient_symmetric: {
        const seep::Vec<Dim> g =
            op == Op::gradient_symmetric
                ? seep::gradient_symmetric(i64, list, pairs, mass, rho, F)
                : seep::gradient_difference(i64, list, pairs, Vol, F,
                                            op == Op::gradient_corrected ? &L[i] : nullptr);
        sum.add((g - grad_exact[i]).norm(), grad_exact[i].norm());
        break;
      }
      case Op::divergence:
        sum.add(std::abs(seep::divergence(i64, list, pairs, Vol, Vv) - div_exact[i]),
                std::abs(div_exact[i]));
        break;
      case Op::divergence_corrected:
        sum.add(
            std::abs(seep::divergence_corrected(i64, list, pairs, Vol, Vv, L[i]) - div_exact[i]),
            std::abs(div_exact[i]));
        break;
      case Op::laplacian_morris:
        sum.add(std::abs(seep::laplacian(i64, list, pairs, Vol, F, eta2) - lap_exact[i]),
                std::abs(lap_exact[i]));
        break;
      case Op::laplacian_lsq:
        sum.add(std::abs(seep::laplacian_least_squares(i64, list, lsq, F) - lap_exact[i]),
                std::abs(lap_exact[i]));
        break;
      }
    }
    run.errors.push_back(sum.result(seconds_since(t1)));
  }
  return run;
}

struct Lattice {
  std::string name;
  double amplitude;
};

template <int Dim>
void run_dim(const std::vector<int>& resolutions, double h_over_dx, unsigned seed,
             const std::string& label, seep::verification::CaseRecords& records,
             std::vector<std::string>& summary) {
  // Regular first: the perturbed lattices' disorder error is measured against it.
  const std::vector<Lattice> lattices{
      {"regular", 0.0}, {"perturbed_10", 0.10}, {"perturbed_25", 0.25}};
  const seep::Kernel<Dim> unit_kernel(seep::KernelType::cubic_spline, h_over_dx);
  const auto [m1, m2] = lattice_moments<Dim>(unit_kernel, 1.0, 0.01 * h_over_dx * h_over_dx);
  const std::string dim_text = "dim=" + std::to_string(Dim);
  std::vector<std::vector<double>> regular_l2(std::size(all_ops)); // by op, over resolutions
  {
    MetricRecord r;
    r.suite = "verification";
    r.case_name = label;
    r.dim = Dim;
    r.threads = seep::omp_threads();
    r.variant = "lattice=regular,h/dx=" + number_text(h_over_dx) + "," + dim_text;
    r.metric = "lattice_moment_gradient";
    r.value = m1;
    r.message = "1 in the continuum; floor of the uncorrected gradient/divergence |1 - m1|";
    records.add(r);
    r.metric = "lattice_moment_laplacian";
    r.value = m2;
    r.message = "1 in the continuum; floor of the Morris Laplacian |1 - m2| (eta = 0.1 h)";
    records.add(r);
  }
  for (const auto& lat : lattices) {
    std::vector<LatticeRun> runs;
    std::vector<double> dxs;
    for (int nx : resolutions) {
      const unsigned s = seed + 100000u * Dim +
                         1000u * static_cast<unsigned>(std::lround(lat.amplitude * 100)) +
                         static_cast<unsigned>(nx);
      runs.push_back(run_lattice<Dim>(nx, lat.amplitude, h_over_dx, s));
      dxs.push_back(1.0 / nx);
    }
    for (std::size_t o = 0; o < std::size(all_ops); ++o) {
      const Op op = all_ops[o];
      const std::string base =
          std::string("op=") + op_name(op) + ",lattice=" + lat.name + "," + dim_text;
      std::vector<double> l2;
      std::string line = "  " + std::string(op_name(op)) +
                         std::string(22 - std::string(op_name(op)).size(), ' ') + lat.name +
                         std::string(14 - lat.name.size(), ' ');
      for (std::size_t r = 0; r < runs.size(); ++r) {
        const Errors& e = runs[r].errors[o];
        MetricRecord rec;
        rec.suite = "verification";
        rec.case_name = label;
        rec.variant = base + ",nx=" + std::to_string(resolutions[r]);
        rec.dim = Dim;
        rec.dx = dxs[r];
        rec.n_particles = runs[r].n_particles;
        rec.wall_s = runs[r].setup_s + e.wall_s;
        rec.threads = seep::omp_threads();
        if (!std::isfinite(e.l2)) {
          rec.status = "failed";
          rec.message = "non-finite operator value";
        }
        rec.metric = "error_l2_rel";
        if (std::isfinite(e.l2)) rec.value = e.l2;
        records.add(rec);
        rec.metric = "error_linf_rel";
        if (std::isfinite(e.linf)) rec.value = e.linf;
        records.add(rec);
        if (std::isfinite(e.l2)) l2.push_back(e.l2);
        char cell[40];
        std::snprintf(cell, sizeof cell, " %9.3e/%9.3e", e.l2, e.linf);
        line += cell;
      }
      if (lat.amplitude == 0) regular_l2[o] = l2;
      const Expectation ex = expectation(op, lat.amplitude > 0);
      // Uncorrected forms on perturbed lattices are judged on the part of the error the
      // disorder adds (below): the plain order is pre-asymptotic where the lattice's own O(h^2)
      // error still dominates (3D at these sizes).
      const bool judge_disorder = lat.amplitude > 0 && !corrected(op);
      // Order over the finest three (pairwise orders over all runs in the message).
      auto order_record = [&](const std::string& metric, const std::vector<double>& all,
                              bool judged, const std::string& why) {
        const std::size_t first = resolutions.size() >= 3 ? resolutions.size() - 3 : 0;
        MetricRecord rec;
        rec.suite = "verification";
        rec.case_name = label;
        rec.variant = base + ",order";
        rec.dim = Dim;
        rec.dx = dxs.back();
        rec.n_particles = runs.back().n_particles;
        rec.threads = seep::omp_threads();
        for (const auto& run : runs)
          rec.wall_s += run.setup_s + run.errors[o].wall_s;
        const std::vector<double> steps(dxs.begin() + first, dxs.end());
        std::vector<double> errs;
        bool finite = all.size() == dxs.size();
        for (double e : all)
          finite = finite && std::isfinite(e) && e > 0;
        if (finite) errs.assign(all.begin() + first, all.end());
        rec = seep::verification::observed_order_record(rec, metric, steps, errs, steps.size(),
                                                        ex.tolerance);
        if (judged && !ex.comparison.empty())
          rec.comparison = ex.comparison;
        else
          rec.tolerance.reset();
        if (finite) {
          std::ostringstream pairs;
          for (double p : seep::verification::pairwise_orders(dxs, all))
            pairs << number_text(p, 3) << " ";
          rec.message = "pairwise (all) " + pairs.str() + "; expected: " + why;
        }
        records.add(rec);
        return rec;
      };
      std::string why = ex.why;
      if (!corrected(op) && lat.amplitude == 0)
        why += " = " + number_text(std::abs(1 - (op == Op::laplacian_morris ? m2 : m1)), 3);
      if (judge_disorder) why = "judged on observed_order_l2_disorder";
      const MetricRecord plain = order_record("observed_order_l2", l2, !judge_disorder, why);
      char cell[80];
      std::snprintf(cell, sizeof cell, "  order %6.2f %s %s", plain.value ? *plain.value : NAN,
                    plain.tolerance ? ex.comparison.c_str() : "(rec)",
                    plain.tolerance ? number_text(ex.tolerance, 2).c_str() : "");
      line += cell;
      if (judge_disorder) {
        // The disorder's own error: RMS errors of independent parts add in quadrature, so
        // e_dis = sqrt(e^2 - e_regular^2) at the same nx (NaN, a failed record, if e <= e_reg).
        std::vector<double> dis;
        for (std::size_t r = 0; r < l2.size() && r < regular_l2[o].size(); ++r) {
          const double d2 = l2[r] * l2[r] - regular_l2[o][r] * regular_l2[o][r];
          dis.push_back(d2 > 0 ? std::sqrt(d2) : std::numeric_limits<double>::quiet_NaN());
        }
        const MetricRecord d = order_record("observed_order_l2_disorder", dis, true, ex.why);
        std::snprintf(cell, sizeof cell, "  disorder %6.2f %s %s", d.value ? *d.value : NAN,
                      d.tolerance ? ex.comparison.c_str() : "(rec)",
                      d.tolerance ? number_text(ex.tolerance, 2).c_str() : "");
        line += cell;
      }
      summary.push_back(line);
    }
  }
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"SPH operators on manufactured fields (regular and perturbed lattices)"};
  std::vector<int> res2{16, 32, 64, 128}, res3;
  std::vector<int> dims{2, 3};
  std::string results = "results", label = "operators_mms";
  double h_over_dx = 1.2;
  unsigned seed = 20240;
  app.add_option("--resolutions", res2, "nx per direction in 2D (and 3D unless --resolutions-3d)");
  app.add_option("--resolutions-3d", res3, "nx per direction in 3D (default: 8 16 24 32)");
  app.add_option("--dims", dims, "Dimensions to run (2, 3 or both)")->check(CLI::IsMember({2, 3}));
  app.add_option("--h-over-dx", h_over_dx, "Smoothing length over spacing");
  app.add_option("--seed", seed, "Base seed of the lattice perturbations");
  app.add_option("--results", results, "Folder for metrics.jsonl");
  app.add_option("--case", label, "Case name in the records");
  CLI11_PARSE(app, argc, argv);
  if (res3.empty()) res3 = app.count("--resolutions") ? res2 : std::vector<int>{8, 16, 24, 32};

  seep::verification::CaseRecords records(results);
  std::vector<std::string> summary;
  const auto t0 = Clock::now();
  for (int dim : dims) {
    summary.push_back("dim " + std::to_string(dim) + ": L2/Linf relative error at nx = " + [&] {
      std::string s;
      for (int nx : dim == 2 ? res2 : res3)
        s += std::to_string(nx) + " ";
      return s;
    }() + "; order over the finest three");
    if (dim == 2)
      run_dim<2>(res2, h_over_dx, seed, label, records, summary);
    else
      run_dim<3>(res3, h_over_dx, seed, label, records, summary);
  }
  for (const auto& line : summary)
    std::printf("%s\n", line.c_str());
  std::printf("total %.2f s\n", seconds_since(t0));
  return records.finish();
}
