#include "seep/reference/problem_file.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

namespace seep::reference {
namespace {

// Reads one TOML document; every error names the file and the key path.
class Reader {
public:
  Reader(const toml::table& root, std::string source) : root_(root), source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw InputError(source_ + ": " + path + ": " + what);
  }

  // Unknown keys are errors: a misspelt key must not silently fall back to a default.
  void only_keys(const toml::table& table, const std::string& path,
                 std::initializer_list<std::string_view> allowed) const {
    for (const auto& [key, value] : table) {
      (void)value;
      if (std::find(allowed.begin(), allowed.end(), key.str()) == allowed.end()) {
        std::string list;
        for (auto a : allowed)
          list += (list.empty() ? "" : ", ") + std::string(a);
        fail(path.empty() ? std::string(key.str()) : path + "." + std::string(key.str()),
             "unknown key (allowed: " + list + ")");
      }
    }
  }

  const toml::table* table(const toml::table& parent, std::string_view key, const std::string& path,
                           bool required) const {
    const toml::node* node = parent.get(key);
    if (!node) {
      if (required) fail(path, "missing table");
      return nullptr;
    }
    if (!node->is_table()) fail(path, "must be a table");
    return node->as_table();
  }

  std::optional<double> real(const toml::table& t, std::string_view key,
                             const std::string& path) const {
    const toml::node* node = t.get(key);
    if (!node) return std::nullopt;
    if (const auto* i = node->as_integer()) return static_cast<double>(i->get());
    if (const auto* f = node->as_floating_point()) return f->get();
    fail(path, "must be a number");
  }

  double required_real(const toml::table& t, std::string_view key, const std::string& path) const {
    const auto v = real(t, key, path);
    if (!v) fail(path, "missing number");
    return *v;
  }

  std::optional<std::string> string(const toml::table& t, std::string_view key,
                                    const std::string& path) const {
    const toml::node* node = t.get(key);
    if (!node) return std::nullopt;
    if (const auto* s = node->as_string()) return s->get();
    fail(path, "must be a string");
  }

  std::vector<double> reals(const toml::node& node, const std::string& path) const {
    const auto* array = node.as_array();
    if (!array) fail(path, "must be an array of numbers");
    std::vector<double> out;
    for (const auto& element : *array) {
      if (const auto* i = element.as_integer())
        out.push_back(static_cast<double>(i->get()));
      else if (const auto* f = element.as_floating_point())
        out.push_back(f->get());
      else
        fail(path, "must be an array of numbers");
    }
    return out;
  }

  Point point(const toml::node& node, const std::string& path) const {
    const auto v = reals(node, path);
    if (v.size() != 2) fail(path, "must be a point [x, z]");
    return {v[0], v[1]};
  }

  std::vector<Point> points(const toml::node& node, const std::string& path) const {
    const auto* array = node.as_array();
    if (!array) fail(path, "must be an array of points [[x, z], ...]");
    std::vector<Point> out;
    for (std::size_t i = 0; i < array->size(); ++i)
      out.push_back(point(*array->get(i), path + "[" + std::to_string(i) + "]"));
    return out;
  }

  const toml::table& root() const { return root_; }

private:
  const toml::table& root_;
  std::string source_;
};

PorousMaterial read_material(const Reader& r) {
  const toml::table& t = *r.table(r.root(), "material", "material", true);
  r.only_keys(t, "material",
              {"porosity", "d50", "law", "alpha_c", "beta_c", "nu", "g", "specific_gravity"});
  PorousMaterial m;
  m.porosity = r.required_real(t, "porosity", "material.porosity");
  m.d50 = r.required_real(t, "d50", "material.d50");
  m.drag_law = r.string(t, "law", "material.law").value_or("irmay");
  const auto alpha = r.real(t, "alpha_c", "material.alpha_c");
  const auto beta = r.real(t, "beta_c", "material.beta_c");
  if (m.drag_law == "custom") {
    if (!alpha || !beta) r.fail("material", "law = \"custom\" needs alpha_c and beta_c");
    m.alpha_c = *alpha;
    m.beta_c = *beta;
  } else if (alpha || beta) {
    r.fail("material", "alpha_c and beta_c are set by law = \"" + m.drag_law +
                           "\"; give law = \"custom\" to choose them");
  }
  m.nu = r.real(t, "nu", "material.nu").value_or(m.nu);
  m.g = r.real(t, "g", "material.g").value_or(m.g);
  m.specific_gravity = r.real(t, "specific_gravity", "material.specific_gravity");
  try {
    return with_named_coefficients(m);
  } catch (const InputError& e) {
    r.fail("material", e.what());
  }
}

BoundaryCondition read_segment(const Reader& r, const toml::node& node, const std::string& path) {
  const auto* t = node.as_table();
  if (!t) r.fail(path, "must be an inline table {type = ..., name = ...}");
  r.only_keys(*t, path, {"type", "name", "head"});
  const auto type = r.string(*t, "type", path + ".type");
  const auto name = r.string(*t, "name", path + ".name");
  if (!name || name->empty()) r.fail(path + ".name", "every segment needs a name");
  if (type == "no_flow") {
    if (t->get("head")) r.fail(path + ".head", "a no_flow segment has no head");
    return BoundaryCondition::no_flow(*name);
  }
  if (type != "head") r.fail(path + ".type", "must be \"head\" or \"no_flow\"");
  const auto head = r.real(*t, "head", path + ".head");
  if (!head) r.fail(path + ".head", "a head segment needs head = <metres>");
  return BoundaryCondition::constant_head(*name, *head);
}

void read_geometry(const Reader& r, SeepageProblem& p) {
  const toml::table& t = *r.table(r.root(), "geometry", "geometry", true);
  r.only_keys(t, "geometry", {"vertices", "edges"});
  const toml::node* vertices = t.get("vertices");
  if (!vertices) r.fail("geometry.vertices", "missing");
  p.vertices = r.points(*vertices, "geometry.vertices");
  const toml::node* edges = t.get("edges");
  const auto* array = edges ? edges->as_array() : nullptr;
  if (!array) r.fail("geometry.edges", "missing array of tables [[geometry.edges]]");
  for (std::size_t i = 0; i < array->size(); ++i) {
    const std::string path = "geometry.edges[" + std::to_string(i) + "]";
    const auto* e = array->get(i)->as_table();
    if (!e) r.fail(path, "must be a table");
    r.only_keys(*e, path, {"split_at", "segments"});
    PolygonEdge edge;
    if (const toml::node* split = e->get("split_at"))
      edge.split_points = r.points(*split, path + ".split_at");
    const toml::node* segments = e->get("segments");
    const auto* list = segments ? segments->as_array() : nullptr;
    if (!list || list->empty()) r.fail(path + ".segments", "missing array of segments");
    for (std::size_t k = 0; k < list->size(); ++k)
      edge.segments.push_back(
          read_segment(r, *list->get(k), path + ".segments[" + std::to_string(k) + "]"));
    p.edges.push_back(std::move(edge));
  }
}

void read_queries(const Reader& r, SeepageProblem& p) {
  if (const toml::node* list = r.root().get("query")) {
    const auto* array = list->as_array();
    if (!array) r.fail("query", "must be an array of tables [[query]]");
    for (std::size_t i = 0; i < array->size(); ++i) {
      const std::string path = "query[" + std::to_string(i) + "]";
      const auto* q = array->get(i)->as_table();
      if (!q) r.fail(path, "must be a table");
      r.only_keys(*q, path, {"name", "position"});
      const auto name = r.string(*q, "name", path + ".name");
      const toml::node* position = q->get("position");
      if (!name || !position) r.fail(path, "needs name and position");
      p.query_points.push_back({*name, r.point(*position, path + ".position")});
    }
  }
  if (const toml::table* grid = r.table(r.root(), "query_grid", "query_grid", false)) {
    r.only_keys(*grid, "query_grid", {"prefix", "columns", "rows"});
    const std::string prefix = r.string(*grid, "prefix", "query_grid.prefix").value_or("Q");
    const toml::node* columns = grid->get("columns");
    const toml::node* rows = grid->get("rows");
    if (!columns || !rows) r.fail("query_grid", "needs columns = [x...] and rows = [z...]");
    const auto xs = r.reals(*columns, "query_grid.columns");
    const auto zs = r.reals(*rows, "query_grid.rows");
    // Column-major numbering from 1, as the Kasama gauges: point (c, r) is rows*c + r + 1.
    for (std::size_t c = 0; c < xs.size(); ++c)
      for (std::size_t k = 0; k < zs.size(); ++k)
        p.query_points.push_back(
            {prefix + std::to_string(zs.size() * c + k + 1), Point(xs[c], zs[k])});
  }
  std::set<std::string> names;
  for (const auto& q : p.query_points)
    if (!names.insert(q.name).second) r.fail("query", "two query points are named " + q.name);
}

StudySettings read_study(const Reader& r) {
  StudySettings s;
  const toml::table& grids = *r.table(r.root(), "grids", "grids", true);
  r.only_keys(grids, "grids", {"spacings"});
  const toml::node* spacings = grids.get("spacings");
  if (!spacings) r.fail("grids.spacings", "missing");
  s.spacings = r.reals(*spacings, "grids.spacings");
  if (const toml::table* t = r.table(r.root(), "solver", "solver", false)) {
    r.only_keys(*t, "solver", {"method", "tolerance", "max_iterations"});
    const auto method = r.string(*t, "method", "solver.method").value_or("newton");
    if (method == "newton")
      s.solver.method = NonlinearMethod::newton;
    else if (method == "picard")
      s.solver.method = NonlinearMethod::picard;
    else
      r.fail("solver.method", "must be \"newton\" or \"picard\"");
    s.solver.tolerance = r.real(*t, "tolerance", "solver.tolerance").value_or(s.solver.tolerance);
    if (!(s.solver.tolerance > 0.0 && s.solver.tolerance < 1e-2))
      r.fail("solver.tolerance", "must lie in (0, 0.01)");
    const auto iterations = r.real(*t, "max_iterations", "solver.max_iterations");
    if (iterations) {
      if (!(*iterations >= 1 && *iterations <= 10000))
        r.fail("solver.max_iterations", "must lie in [1, 10000]");
      s.solver.max_iterations = static_cast<int>(*iterations);
    }
  }
  s.singular_exclusion_radius = s.spacings.empty() ? 0.0 : s.spacings.front();
  if (const toml::table* t = r.table(r.root(), "report", "report", false)) {
    r.only_keys(*t, "report", {"singular_exclusion_radius"});
    s.singular_exclusion_radius =
        r.real(*t, "singular_exclusion_radius", "report.singular_exclusion_radius")
            .value_or(s.singular_exclusion_radius);
    if (!(s.singular_exclusion_radius >= 0.0))
      r.fail("report.singular_exclusion_radius", "must be >= 0");
  }
  return s;
}

Acceptance read_acceptance(const Reader& r) {
  Acceptance a;
  if (const toml::table* t = r.table(r.root(), "acceptance", "acceptance", false)) {
    r.only_keys(*t, "acceptance",
                {"head_gci_max_over_head_scale", "head_order_min", "outflow_gci_rel_max",
                 "flux_balance_rel_max"});
    a.head_gci_max_over_head_scale =
        r.real(*t, "head_gci_max_over_head_scale", "acceptance.head_gci_max_over_head_scale");
    a.head_order_min = r.real(*t, "head_order_min", "acceptance.head_order_min");
    a.outflow_gci_rel_max = r.real(*t, "outflow_gci_rel_max", "acceptance.outflow_gci_rel_max");
    a.flux_balance_rel_max = r.real(*t, "flux_balance_rel_max", "acceptance.flux_balance_rel_max");
  }
  return a;
}

} // namespace

ProblemFile parse_problem(std::string_view text, const std::string& source_name,
                          const ProblemOverrides& overrides) {
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << source_name << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
        << e.description();
    throw InputError(msg.str());
  }
  const Reader r(root, source_name);
  r.only_keys(root, "",
              {"problem", "material", "geometry", "grids", "solver", "report", "query",
               "query_grid", "acceptance"});
  ProblemFile f;
  if (const toml::table* t = r.table(root, "problem", "problem", false)) {
    r.only_keys(*t, "problem", {"name", "title"});
    f.problem.name = r.string(*t, "name", "problem.name").value_or("");
  }
  if (f.problem.name.empty()) f.problem.name = "seepage";
  f.problem.material = read_material(r);
  read_geometry(r, f.problem);
  read_queries(r, f.problem);
  f.study = read_study(r);
  f.acceptance = read_acceptance(r);

  for (const auto& [name, value] : overrides.heads) {
    bool found = false;
    for (auto& edge : f.problem.edges)
      for (auto& segment : edge.segments)
        if (segment.type == BoundaryType::head && segment.name == name) {
          segment = BoundaryCondition::constant_head(name, value);
          found = true;
        }
    if (!found)
      throw InputError(source_name + ": --head " + name + ": no head segment of that name");
  }
  if (!overrides.spacings.empty()) f.study.spacings = overrides.spacings;
  try {
    validate(f.problem);
  } catch (const InputError& e) {
    throw InputError(source_name + ": " + e.what());
  }
  return f;
}

ProblemFile load_problem_file(const std::string& path, const ProblemOverrides& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the problem file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_problem(text.str(), path, overrides);
}

} // namespace seep::reference
