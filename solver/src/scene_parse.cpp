// Scene parsing: TOML text -> validated seep::Scene. Every per-key check is driven by the schema
// table (scene_schema.cpp); only checks that relate several keys are written out here.
#include "seep/scene.hpp"
#include "seep/scene_schema.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>

namespace seep {
namespace {

// Text of every parsed document by its source path, so messages can quote values as written.
using SourceTexts = std::map<std::string, std::string, std::less<>>;

constexpr std::string_view default_source = "<default>";
constexpr std::size_t max_quoted_length = 80; // messages stay one readable line

// ---------------------------------------------------------------------------------------------
// TOML text out

std::string float_text(double value) {
  std::string text = format_number(value);
  // "1" would read back as an integer; inf and nan contain an 'n'.
  if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
  return text;
}

bool is_bare_key(std::string_view key) {
  return !key.empty() && std::all_of(key.begin(), key.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

// A TOML basic string. toml++ prefers 'literal' strings, which read oddly in messages.
std::string quoted(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
    case '"':
      out += "\\\"";
      break;
    case '\\':
      out += "\\\\";
      break;
    case '\n':
      out += "\\n";
      break;
    case '\t':
      out += "\\t";
      break;
    case '\r':
      out += "\\r";
      break;
    default:
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) {
        char escaped[8];
        std::snprintf(escaped, sizeof escaped, "\\u%04X", static_cast<unsigned>(c));
        out += escaped;
      } else {
        out += c;
      }
    }
  }
  return out + "\"";
}

std::string key_text(std::string_view key) {
  return is_bare_key(key) ? std::string(key) : quoted(key);
}

// One value on one line. toml++'s own printer writes 0.1 as 0.10000000000000001; the shortest
// round-trip form keeps the stored scene readable.
std::string value_text(const toml::node& node) {
  if (const auto* s = node.as_string()) return quoted(s->get());
  if (const auto* i = node.as_integer()) return std::to_string(i->get());
  if (const auto* f = node.as_floating_point()) return float_text(f->get());
  if (const auto* b = node.as_boolean()) return b->get() ? "true" : "false";
  if (const auto* array = node.as_array()) {
    std::string out = "[";
    for (std::size_t i = 0; i < array->size(); ++i)
      out += (i > 0 ? ", " : "") + value_text(*array->get(i));
    return out + "]";
  }
  if (const auto* table = node.as_table()) {
    if (table->empty()) return "{}";
    std::string out = "{ ";
    bool first = true;
    for (const auto& [key, value] : *table) {
      out += (first ? "" : ", ") + key_text(key.str()) + " = " + value_text(value);
      first = false;
    }
    return out + " }";
  }
  std::ostringstream out; // dates and times
  node.visit([&](const auto& n) { out << n; });
  return out.str();
}

std::string table_text(const toml::table& table, std::string_view section) {
  std::string out;
  std::set<std::string, std::less<>> written;
  for (const SchemaKey* key : schema_keys(section)) {
    if (const toml::node* value = table.get(key->name())) {
      out += std::string(key->name()) + " = " + value_text(*value) + "\n";
      written.emplace(key->name());
    }
  }
  for (const auto& [key, value] : table)
    if (!written.contains(key.str())) out += key_text(key.str()) + " = " + value_text(value) + "\n";
  return out;
}

// The whole scene in schema order (toml++ would sort the sections alphabetically).
std::string document_text(const toml::table& root) {
  std::string out;
  for (const SchemaSection& section : scene_sections()) {
    const toml::node* node = root.get(section.name);
    if (!node) continue;
    const std::string name(section.name);
    if (const auto* array = node->as_array()) {
      for (const auto& entry : *array)
        out += "\n[[" + name + "]]\n" + table_text(*entry.as_table(), section.name);
    } else {
      out += "\n[" + name + "]\n" + table_text(*node->as_table(), section.name);
    }
  }
  return out.empty() ? out : out.substr(1);
}

// ---------------------------------------------------------------------------------------------
// Quoting values as written

std::size_t skip_codepoints(std::string_view text, std::size_t pos, std::size_t count) {
  // toml++ counts columns in code points, not bytes.
  while (count > 0 && pos < text.size()) {
    ++pos;
    while (pos < text.size() && (static_cast<unsigned char>(text[pos]) & 0xC0) == 0x80)
      ++pos;
    --count;
  }
  return pos;
}

std::string slice(std::string_view text, const toml::source_region& region) {
  std::size_t line_start = 0;
  for (toml::source_index line = 1; line < region.begin.line; ++line) {
    line_start = text.find('\n', line_start);
    if (line_start == std::string_view::npos) return {};
    ++line_start;
  }
  const std::size_t begin = skip_codepoints(text, line_start, region.begin.column - 1);
  const std::size_t end = skip_codepoints(text, begin, region.end.column - region.begin.column);
  return std::string(text.substr(begin, end - begin));
}

std::string shorten(std::string text) {
  if (text.size() <= max_quoted_length) return text;
  std::size_t cut = max_quoted_length - 3;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80)
    --cut;
  return text.substr(0, cut) + "...";
}

std::string as_written(const toml::node& node, const SourceTexts& texts) {
  const toml::source_region& region = node.source();
  std::string text;
  // A value spread over several lines is re-printed so the message stays one line.
  if (region.path && region.begin.line > 0 && region.begin.line == region.end.line &&
      region.end.column > region.begin.column) {
    if (auto it = texts.find(*region.path); it != texts.end()) text = slice(it->second, region);
  }
  if (text.empty()) text = value_text(node);
  return shorten(std::move(text));
}

// ---------------------------------------------------------------------------------------------
// Conversions of validated nodes

double real_of(const toml::node& node) {
  if (const auto* i = node.as_integer()) return static_cast<double>(i->get());
  return node.as_floating_point()->get();
}

std::vector<double> reals_of(const toml::node& node) {
  std::vector<double> out;
  for (const auto& element : *node.as_array())
    out.push_back(real_of(element));
  return out;
}

std::vector<bool> bools_of(const toml::node& node) {
  std::vector<bool> out;
  for (const auto& element : *node.as_array())
    out.push_back(element.as_boolean()->get());
  return out;
}

std::vector<std::string> strings_of(const toml::node& node) {
  std::vector<std::string> out;
  for (const auto& element : *node.as_array())
    out.push_back(element.as_string()->get());
  return out;
}

std::vector<std::array<double, 2>> points_of(const toml::node& node) {
  std::vector<std::array<double, 2>> out;
  for (const auto& element : *node.as_array()) {
    const auto& point = *element.as_array();
    out.push_back({real_of(*point.get(0)), real_of(*point.get(1))});
  }
  return out;
}

std::string short_number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", value);
  return buffer;
}

std::string count_text(double count) {
  return count < 1e15 ? std::to_string(std::llround(count)) : short_number(count);
}

bool in_range(double value, const SchemaRange& r) {
  const bool above_lo = r.lo_open ? value > r.lo : value >= r.lo;
  const bool below_hi = r.hi_open ? value < r.hi : value <= r.hi;
  return above_lo && below_hi;
}

bool is_number(const toml::node& node) {
  return node.is_integer() || node.is_floating_point();
}

const SchemaKey& schema_key(std::string_view path) {
  for (const SchemaKey& key : scene_schema())
    if (key.path == path) return key;
  throw std::logic_error("scene schema has no key " + std::string(path));
}

std::string allowed_keys(std::string_view section) {
  std::string list;
  for (const SchemaKey* key : schema_keys(section))
    list += (list.empty() ? "" : ", ") + std::string(key->name());
  return list;
}

std::string section_header(const SchemaSection& section) {
  const std::string name(section.name);
  return section.array_of_tables ? "[[" + name + "]]" : "[" + name + "]";
}

std::string allowed_sections() {
  std::string list;
  for (const SchemaSection& section : scene_sections())
    list += (list.empty() ? "" : ", ") + section_header(section);
  return list;
}

// Lattice indices i with lo <= origin + (i + 1/2) dx <= hi, as [first, last]; empty if first >
// last.
std::pair<double, double> lattice_span(double lo, double hi, double origin, double dx) {
  constexpr double eps = 1e-9; // a region edge exactly on a lattice point includes it
  return {std::ceil((lo - origin) / dx - 0.5 - eps), std::floor((hi - origin) / dx - 0.5 + eps)};
}

double polygon_area(const std::vector<std::array<double, 2>>& vertices) {
  double twice_area = 0.0;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const auto& a = vertices[i];
    const auto& b = vertices[(i + 1) % vertices.size()];
    twice_area += a[0] * b[1] - b[0] * a[1];
  }
  return 0.5 * std::abs(twice_area);
}

// Beyond this many lattice rows a polygon is not scanned (taken as non-empty, not overlapping):
// a scene 100 times finer than any run here. At 1e7 one polygon took 1.6 s to check (44 s under
// ASan; the fuzzer's timeout input verification/fuzz/regressions/polygon_of_9e6_rows.toml).
constexpr double max_rows = 1e5;

// Sorted, disjoint x-intervals where the line at height y lies inside a 2D region.
using Intervals = std::vector<std::pair<double, double>>;

Intervals polygon_row(const std::vector<std::array<double, 2>>& vertices, double y) {
  std::vector<double> crossings;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const auto& a = vertices[i];
    const auto& b = vertices[(i + 1) % vertices.size()];
    if ((a[1] > y) != (b[1] > y))
      crossings.push_back(a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1]));
  }
  std::sort(crossings.begin(), crossings.end());
  Intervals out;
  for (std::size_t i = 0; i + 1 < crossings.size(); i += 2)
    out.emplace_back(crossings[i], crossings[i + 1]);
  return out;
}

// slack: a box edge this close to the row counts as on it, as in lattice_span.
Intervals region_row(const Region& region, double y, double slack) {
  if (region.shape == Region::Shape::polygon) return polygon_row(region.vertices, y);
  if (region.lo[1] - slack <= y && y <= region.hi[1] + slack) return {{region.lo[0], region.hi[0]}};
  return {};
}

Intervals intersect(const Intervals& a, const Intervals& b) {
  Intervals out;
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const double lo = std::max(a[i].first, b[j].first);
    const double hi = std::min(a[i].second, b[j].second);
    if (lo <= hi) out.emplace_back(lo, hi);
    if (a[i].second < b[j].second)
      ++i;
    else
      ++j;
  }
  return out;
}

// Lattice rows (as [first, last] indices) where the 2D regions a and b might both lie, from
// their bounding boxes (a polygon's as region_of set it).
std::pair<double, double> common_rows(const Region& a, const Region& b,
                                      const std::vector<double>& origin, double dx) {
  return lattice_span(std::max(a.lo[1], b.lo[1]), std::min(a.hi[1], b.hi[1]), origin[1], dx);
}

bool polygon_has_lattice_point(const std::vector<std::array<double, 2>>& vertices,
                               const std::vector<double>& origin, double dx) {
  double y_lo = vertices[0][1], y_hi = vertices[0][1];
  for (const auto& v : vertices) {
    y_lo = std::min(y_lo, v[1]);
    y_hi = std::max(y_hi, v[1]);
  }
  const auto [first_row, last_row] = lattice_span(y_lo, y_hi, origin[1], dx);
  if (last_row - first_row > max_rows) return true;
  for (double row = first_row; row <= last_row; ++row) {
    for (const auto& [x_lo, x_hi] : polygon_row(vertices, origin[1] + (row + 0.5) * dx)) {
      const auto [first, last] = lattice_span(x_lo, x_hi, origin[0], dx);
      if (first <= last) return true;
    }
  }
  return false;
}

// The (x, vertical) section of a region or of the lattice origin, given in a space of
// origin.size() dimensions: a 3D box's rectangle; a polygon's vertices already are (in 3D, the
// section of its prism across the domain).
Region section_of(const Region& r, std::size_t dim) {
  if (dim != 3) return r;
  Region out = r;
  if (r.lo.size() == 3) out.lo = {r.lo[0], r.lo[2]}, out.hi = {r.hi[0], r.hi[2]};
  return out;
}

std::vector<double> section_of(const std::vector<double>& origin) {
  return origin.size() == 3 ? std::vector<double>{origin[0], origin[2]} : origin;
}

// Whether two regions share volume, not just a face. Boxes (any dimension) are compared exactly.
// Otherwise the test is whether a lattice point of b's section lies inside a's, away from a's
// boundary (a prism spans the domain across y, so in 3D the sections decide): that misses
// overlaps thinner than dx, which hold no particle anyway, so it is good enough.
bool regions_overlap(const Region& a, const Region& b, const std::vector<double>& origin,
                     double dx) {
  const double touch = 1e-6 * dx; // closer than this to a's boundary counts as touching
  const double slack = 1e-9 * dx; // as lattice_span
  if (a.shape == Region::Shape::box && b.shape == Region::Shape::box) {
    for (std::size_t d = 0; d < a.lo.size(); ++d)
      if (std::min(a.hi[d], b.hi[d]) - std::max(a.lo[d], b.lo[d]) <= touch) return false;
    return true;
  }
  if (origin.size() == 3)
    return regions_overlap(section_of(a, 3), section_of(b, 3), section_of(origin), dx);
  const auto [first_row, last_row] = common_rows(a, b, origin, dx);
  if (last_row - first_row > max_rows) return false; // too large to scan: not refused
  for (double row = first_row; row <= last_row; ++row) {
    const double y = origin[1] + (row + 0.5) * dx;
    // Inside a both just above and just below the row, and away from its sides.
    Intervals inner;
    for (const auto& [lo, hi] :
         intersect(region_row(a, y - touch, slack), region_row(a, y + touch, slack)))
      if (hi - lo > 2 * touch) inner.emplace_back(lo + touch, hi - touch);
    for (const auto& [x_lo, x_hi] : intersect(inner, region_row(b, y, slack))) {
      const auto [first, last] = lattice_span(x_lo, x_hi, origin[0], dx);
      if (first <= last) return true;
    }
  }
  return false;
}

// Volume shared by two regions, in units of dx^dim: exact for boxes, else the count of lattice
// points in both sections (in 3D times their common length across y), or 0 when there are too
// many rows to scan.
double common_cells(const Region& a, const Region& b, const std::vector<double>& origin,
                    double dx) {
  if (a.shape == Region::Shape::box && b.shape == Region::Shape::box) {
    double cells = 1.0;
    for (std::size_t d = 0; d < a.lo.size(); ++d)
      cells *= std::max(0.0, std::min(a.hi[d], b.hi[d]) - std::max(a.lo[d], b.lo[d])) / dx;
    return cells;
  }
  if (origin.size() == 3) {
    const double across = std::max(0.0, std::min(a.hi[1], b.hi[1]) - std::max(a.lo[1], b.lo[1]));
    return across / dx * common_cells(section_of(a, 3), section_of(b, 3), section_of(origin), dx);
  }
  const auto [first_row, last_row] = common_rows(a, b, origin, dx);
  if (last_row - first_row > max_rows) return 0.0;
  const double slack = 1e-9 * dx; // as lattice_span
  double count = 0.0;
  for (double row = first_row; row <= last_row; ++row) {
    const double y = origin[1] + (row + 0.5) * dx;
    for (const auto& [x_lo, x_hi] : intersect(region_row(a, y, slack), region_row(b, y, slack))) {
      const auto [first, last] = lattice_span(x_lo, x_hi, origin[0], dx);
      count += std::max(0.0, last - first + 1);
    }
  }
  return count;
}

std::string particle_estimate_text(const ParticleEstimate& e) {
  return "scene needs about " + count_text(e.total()) + " particles (fluid " + count_text(e.fluid) +
         ", walls " + count_text(e.walls) + ")";
}

// ---------------------------------------------------------------------------------------------
// Validation and extraction

class SceneReader {
public:
  SceneReader(const toml::table& root, std::string file, const SourceTexts& texts,
              std::set<std::string, std::less<>> overridden)
      : root_(root), file_(std::move(file)), texts_(texts), overridden_(std::move(overridden)) {}

  Scene read() {
    check_structure();
    Scene scene = extract();
    check_geometry(scene);
    check_walls(scene);
    check_flume(scene);
    check_periodic_lengths(scene);
    check_remeshing(scene);
    check_particle_count(scene);
    check_time_step(scene);
    return scene;
  }

private:
  [[noreturn]] void fail(std::string_view path, const toml::node* value,
                         std::string_view what) const {
    std::string message = file_ + ": ";
    if (overridden_.contains(path)) message += "--set ";
    message += std::string(path);
    // A whole table is not worth quoting; its key says where it is.
    if (value && !value->is_table()) message += " = " + as_written(*value, texts_);
    message += ": " + std::string(what);
    std::replace(message.begin(), message.end(), '\n', ' ');
    throw SceneError(message);
  }

  std::string written(const toml::node& value) const { return as_written(value, texts_); }

  // --- per-key checks, from the schema ---

  void check_structure() {
    for (const auto& [key, value] : root_)
      if (!find_schema_section(key.str()))
        fail(key.str(), &value, "unknown key (allowed at top level: " + allowed_sections() + ")");

    for (const SchemaSection& section : scene_sections()) {
      const std::string name(section.name);
      const toml::node* node = root_.get(name);
      if (!section.array_of_tables) {
        if (node && !node->is_table())
          fail(name, node, "must be a table (" + section_header(section) + ")");
        check_table(node ? node->as_table() : nullptr, section, name);
      } else {
        // An empty array is a valid (empty) array of tables; toml++ says it is not.
        const toml::array* entries = node ? node->as_array() : nullptr;
        if (node && !(entries && (entries->empty() || entries->is_array_of_tables())))
          fail(name, node, "must be an array of tables (" + section_header(section) + ")");
        const std::size_t count = entries ? entries->size() : 0;
        if (count < static_cast<std::size_t>(section.min_count))
          fail(name, nullptr,
               "at least " + std::to_string(section.min_count) + " " + section_header(section) +
                   " entry is required");
        for (std::size_t i = 0; i < count; ++i)
          check_table(entries->get(i)->as_table(), section, name + "[" + std::to_string(i) + "]");
      }
      if (section.name == "scene") dim_ = static_cast<int>(root_["scene"]["dimension"].value_or(2));
    }
  }

  void check_table(const toml::table* table, const SchemaSection& section,
                   const std::string& prefix) {
    if (table) {
      for (const auto& [key, value] : *table)
        if (!find_schema_key(section.name, key.str()))
          fail(prefix + "." + std::string(key.str()), &value,
               "unknown key (allowed in " + section_header(section) + ": " +
                   allowed_keys(section.name) + ")");
    }
    for (const SchemaKey* key : schema_keys(section.name))
      check_key(table, *key, prefix + "." + std::string(key->name()));
  }

  void check_key(const toml::table* table, const SchemaKey& key, const std::string& path) {
    const toml::node* node = table ? table->get(key.name()) : nullptr;
    const std::string allowed = schema_allowed_text(key);
    const std::string expected = schema_type_text(key) + (allowed.empty() ? "" : ", " + allowed);
    if (key.presence == Presence::conditional) {
      const bool applies = condition_holds(table, key);
      if (node && !applies) fail(path, node, "only allowed when " + std::string(key.required_when));
      if (!node && applies)
        fail(path, nullptr,
             "missing required key when " + std::string(key.required_when) + " (" + expected + ")");
    }
    if (!node) {
      if (key.presence == Presence::required)
        fail(path, nullptr, "missing required key (" + expected + ")");
      return;
    }
    check_value(key, *node, path);
  }

  // required_when reads `sibling = "value"`; an absent sibling takes its default.
  bool condition_holds(const toml::table* table, const SchemaKey& key) {
    const std::string_view condition = key.required_when;
    const std::size_t eq = condition.find('=');
    auto trim = [](std::string_view s) {
      const auto b = s.find_first_not_of(" \"");
      const auto e = s.find_last_not_of(" \"");
      return b == std::string_view::npos ? std::string_view{} : s.substr(b, e - b + 1);
    };
    const std::string_view sibling_name = trim(condition.substr(0, eq));
    const std::string_view wanted = trim(condition.substr(eq + 1));
    const SchemaKey* sibling = find_schema_key(key.section(), sibling_name);
    if (!sibling) throw std::logic_error("scene schema: bad condition " + std::string(condition));
    const toml::node& value = value_or_default(table, *sibling);
    return value.is_string() && value.as_string()->get() == wanted;
  }

  void check_value(const SchemaKey& key, const toml::node& node, const std::string& path) {
    const std::string allowed = schema_allowed_text(key);
    auto check_number = [&](const toml::node& n, const std::string& what) {
      if (!is_number(n)) fail(path, &node, "must be " + what);
      const double value = real_of(n);
      if (!std::isfinite(value)) fail(path, &node, "must be finite");
      if (!in_range(value, key.range))
        fail(path, &node, (&n == &node ? "must be " : "each element must be ") + allowed);
    };
    switch (key.type) {
    case SchemaType::real:
      check_number(node, "a number");
      return;
    case SchemaType::integer: {
      if (!node.is_integer()) fail(path, &node, "must be an integer");
      const auto value = node.as_integer()->get();
      if (!in_range(static_cast<double>(value), key.range)) fail(path, &node, "must be " + allowed);
      if (!key.choices.empty() && std::find(key.choices.begin(), key.choices.end(),
                                            std::to_string(value)) == key.choices.end())
        fail(path, &node, "must be " + allowed);
      return;
    }
    case SchemaType::string: {
      if (!node.is_string()) fail(path, &node, "must be a string");
      const std::string& value = node.as_string()->get();
      if (!key.choices.empty() &&
          std::find(key.choices.begin(), key.choices.end(), value) == key.choices.end())
        fail(path, &node, "must be " + allowed);
      if (!key.pattern.empty() && !std::regex_match(value, std::regex(std::string(key.pattern))))
        fail(path, &node, "must match " + std::string(key.pattern));
      return;
    }
    case SchemaType::boolean:
      if (!node.is_boolean()) fail(path, &node, "must be true or false");
      return;
    case SchemaType::real_vector:
    case SchemaType::bool_vector: {
      const bool reals = key.type == SchemaType::real_vector;
      const std::string what = "an array of " + std::to_string(dim_) +
                               (reals ? " numbers" : " booleans") +
                               " (scene.dimension = " + std::to_string(dim_) + ")";
      const toml::array* array = node.as_array();
      if (!array || array->size() != static_cast<std::size_t>(dim_))
        fail(path, &node, "must be " + what);
      for (const auto& element : *array) {
        if (reals) {
          check_number(element, what);
        } else if (!element.is_boolean()) {
          fail(path, &node, "must be " + what);
        }
      }
      return;
    }
    case SchemaType::string_list: {
      const toml::array* array = node.as_array();
      if (!array) fail(path, &node, "must be an array of strings");
      std::set<std::string> seen;
      for (const auto& element : *array) {
        if (!element.is_string()) fail(path, &node, "must be an array of strings");
        const std::string& value = element.as_string()->get();
        if (!key.choices.empty() &&
            std::find(key.choices.begin(), key.choices.end(), value) == key.choices.end())
          fail(path, &node, quoted(value) + " is not allowed: " + allowed);
        if (!seen.insert(value).second) fail(path, &node, "lists " + quoted(value) + " twice");
      }
      return;
    }
    case SchemaType::point_list: {
      const std::string what = "an array of at least 3 [x, y] points";
      const toml::array* array = node.as_array();
      if (!array || array->size() < 3) fail(path, &node, "must be " + what);
      for (const auto& element : *array) {
        const toml::array* point = element.as_array();
        if (!point || point->size() != 2) fail(path, &node, "must be " + what);
        for (const auto& coordinate : *point)
          check_number(coordinate, what);
      }
      return;
    }
    }
  }

  // --- extraction ---

  const toml::node& value_or_default(const toml::table* table, const SchemaKey& key) {
    if (const toml::node* node = table ? table->get(key.name()) : nullptr) return *node;
    std::string_view text =
        dim_ == 3 && !key.default_value_3d.empty() ? key.default_value_3d : key.default_value;
    // solver.scheme's preset replaces the schema's default of the keys it names.
    if (scheme_)
      for (const auto& [path, preset] : scheme_->defaults)
        if (path == key.path) text = preset;
    if (key.presence != Presence::defaulted || text.empty())
      throw std::logic_error("scene schema: no default for " + std::string(key.path));
    defaults_.push_back(toml::parse("v = " + std::string(text), default_source));
    return *defaults_.back().get("v");
  }

  const toml::node& value(const toml::table* table, std::string_view path) {
    return value_or_default(table, schema_key(path));
  }

  // A choice key's value as its enum. The checks have refused names outside the schema's
  // choices, which are the enum's table (scene_choices.hpp), so every name read here is one.
  template <class E> E choice(const toml::table* table, std::string_view path) {
    const std::string& name = value(table, path).as_string()->get();
    if (const std::optional<E> c = choice_from_name<E>(name)) return *c;
    throw std::logic_error("scene schema: " + std::string(path) + " = \"" + name +
                           "\" passed the checks but names no value");
  }

  // [[fluid]], [[porous]] and [[solids]] entries share the shape keys. A polygon gets its
  // bounding box: its vertices' in (x, vertical), the domain's across y in 3D.
  Region region_of(const toml::table* table, const std::string& section, const Scene& s) {
    Region region;
    region.shape = choice<Region::Shape>(table, section + "[].shape");
    if (region.shape == Region::Shape::box) {
      region.lo = reals_of(value(table, section + "[].lo"));
      region.hi = reals_of(value(table, section + "[].hi"));
      return region;
    }
    region.vertices = points_of(value(table, section + "[].vertices"));
    region.lo = s.domain_lo;
    region.hi = s.domain_hi;
    if (region.vertices.empty() || region.lo.size() < 2) return region; // refused by the checks
    const std::size_t up = region.lo.size() - 1;
    region.lo[0] = region.hi[0] = region.vertices[0][0];
    region.lo[up] = region.hi[up] = region.vertices[0][1];
    for (const auto& v : region.vertices) {
      region.lo[0] = std::min(region.lo[0], v[0]), region.hi[0] = std::max(region.hi[0], v[0]);
      region.lo[up] = std::min(region.lo[up], v[1]), region.hi[up] = std::max(region.hi[up], v[1]);
    }
    return region;
  }

  const toml::table* section(std::string_view name) const {
    const toml::node* node = root_.get(name);
    return node ? node->as_table() : nullptr;
  }

  Scene extract() {
    Scene s;
    s.source_path = file_;

    const toml::table* scene = section("scene");
    s.name = value(scene, "scene.name").as_string()->get();
    s.title = value(scene, "scene.title").as_string()->get();
    s.dim = dim_;

    const toml::table* domain = section("domain");
    s.domain_lo = reals_of(value(domain, "domain.lo"));
    s.domain_hi = reals_of(value(domain, "domain.hi"));
    s.periodic = bools_of(value(domain, "domain.periodic"));

    const toml::table* disc = section("discretisation");
    s.dx = real_of(value(disc, "discretisation.dx"));
    s.h_over_dx = real_of(value(disc, "discretisation.h_over_dx"));
    s.kernel = choice<KernelType>(disc, "discretisation.kernel");

    for (const auto& entry : *root_.get("fluid")->as_array())
      s.fluid.push_back(region_of(entry.as_table(), "fluid", s));

    if (const toml::node* porous = root_.get("porous")) {
      for (const auto& entry : *porous->as_array()) {
        const toml::table* table = entry.as_table();
        PorousRegion p;
        p.region = region_of(table, "porous", s);
        p.porosity = real_of(value(table, "porous[].porosity"));
        p.d50 = real_of(value(table, "porous[].d50"));
        p.drag_law = choice<DragConstants>(table, "porous[].drag_law");
        // check_key has made sure alpha_c and beta_c are given exactly when the law is custom.
        if (const NamedDragLaw* law = find_drag_law(p.drag_law)) {
          p.alpha_c = law->alpha_c;
          p.beta_c = law->beta_c;
        } else {
          p.alpha_c = real_of(*table->get("alpha_c"));
          p.beta_c = real_of(*table->get("beta_c"));
        }
        p.drag_form = choice<DragForm>(table, "porous[].drag_form");
        s.porous.push_back(std::move(p));
      }
    }

    if (const toml::node* solids = root_.get("solids"))
      for (const auto& entry : *solids->as_array())
        s.solids.push_back(region_of(entry.as_table(), "solids", s));

    const toml::table* walls = section("walls");
    s.wall_faces = strings_of(value(walls, "walls.faces"));
    s.wall_layers = static_cast<int>(value(walls, "walls.layers").as_integer()->get());

    const toml::table* physics = section("physics");
    s.gravity = reals_of(value(physics, "physics.gravity"));
    s.rho = real_of(value(physics, "physics.rho"));
    s.nu = real_of(value(physics, "physics.nu"));
    s.added_mass_coefficient = real_of(value(physics, "physics.added_mass_coefficient"));

    const toml::table* solver = section("solver");
    s.scheme = choice<SchemePresetName>(solver, "solver.scheme");
    scheme_ = &scheme_preset(s.scheme);
    s.alpha = real_of(value(solver, "solver.alpha"));
    s.beta = real_of(value(solver, "solver.beta"));
    s.surface_detection = choice<SurfaceDetection>(solver, "solver.surface_detection");
    s.surface_divergence_fraction = real_of(value(solver, "solver.surface_divergence_fraction"));
    s.surface_neighbor_fraction = real_of(value(solver, "solver.surface_neighbor_fraction"));
    s.pressure_gradient = choice<PressureGradientForm>(solver, "solver.pressure_gradient");
    s.eddy_viscosity = choice<EddyViscosity>(solver, "solver.eddy_viscosity");
    s.smagorinsky_cs = real_of(value(solver, "solver.smagorinsky_cs"));
    s.artificial_viscosity = real_of(value(solver, "solver.artificial_viscosity"));
    s.shifting = choice<ShiftingRule>(solver, "solver.shifting");
    s.shifting_coefficient = real_of(value(solver, "solver.shifting_coefficient"));
    s.shifting_velocity = choice<ShiftedVelocity>(solver, "solver.shifting_velocity");
    s.porosity_profile = choice<PorosityProfile>(solver, "solver.porosity_profile");
    s.drag_treatment = choice<DragTreatment>(solver, "solver.drag_treatment");
    s.alpha_at_porosity_jumps = choice<AlphaAtJumps>(solver, "solver.alpha_at_porosity_jumps");
    s.alpha_near_surface = choice<NearSurface>(solver, "solver.alpha_near_surface");
    s.wall_pressure = choice<WallPressureModel>(solver, "solver.wall_pressure");
    s.wall_contact = choice<WallContactRule>(solver, "solver.wall_contact");
    s.negative_pressure = choice<NegativePressure>(solver, "solver.negative_pressure");
    s.wall_flux = choice<WallFlux>(solver, "solver.wall_flux");
    s.projection_positions = choice<ProjectionPositions>(solver, "solver.projection_positions");
    s.velocity_divergence = choice<VelocityDivergence>(solver, "solver.velocity_divergence");
    s.surface_pressure = choice<SurfacePressureCondition>(solver, "solver.surface_pressure");
    s.laplacian_normalisation =
        choice<LaplacianNormalisation>(solver, "solver.laplacian_normalisation");
    s.density_relaxation_step =
        choice<DensityRelaxationStep>(solver, "solver.density_relaxation_step");
    s.mound_advection = choice<MoundAdvection>(solver, "solver.mound_advection");
    s.time_scheme = choice<TimeScheme>(solver, "solver.time_scheme");
    s.remeshing = choice<Remeshing>(solver, "solver.remeshing");
    s.remesh_interval =
        static_cast<int>(value(solver, "solver.remesh_interval").as_integer()->get());

    const toml::table* ppe = section("ppe");
    s.ppe_backend = choice<PpeBackend>(ppe, "ppe.backend");
    s.ppe_tolerance = real_of(value(ppe, "ppe.tolerance"));
    s.ppe_max_iterations = static_cast<int>(value(ppe, "ppe.max_iterations").as_integer()->get());
    s.ppe_amg_aggressive_levels =
        static_cast<int>(value(ppe, "ppe.amg_aggressive_levels").as_integer()->get());

    const toml::table* time = section("time");
    s.t_end = real_of(value(time, "time.t_end"));
    if (const toml::node* dt = time ? time->get("dt") : nullptr) s.dt = real_of(*dt);
    s.cfl = real_of(value(time, "time.cfl"));
    s.viscous_number = real_of(value(time, "time.viscous_number"));
    s.force_number = real_of(value(time, "time.force_number"));
    if (const toml::node* v = time ? time->get("velocity_scale") : nullptr)
      s.velocity_scale = real_of(*v);
    s.max_steps = static_cast<long>(value(time, "time.max_steps").as_integer()->get());

    const toml::table* output = section("output");
    s.output_interval = real_of(value(output, "output.interval"));
    s.probe_interval = real_of(value(output, "output.probe_interval"));
    s.head_datum = real_of(value(output, "output.head_datum"));
    s.max_particles = static_cast<long>(value(output, "output.max_particles").as_integer()->get());

    if (const toml::node* probes = root_.get("probes")) {
      for (const auto& entry : *probes->as_array()) {
        const toml::table* probe = entry.as_table();
        s.probes.push_back({value(probe, "probes[].name").as_string()->get(),
                            reals_of(value(probe, "probes[].position"))});
      }
    }

    if (const toml::node* zones = root_.get("level_zones")) {
      for (const auto& entry : *zones->as_array()) {
        const toml::table* zone = entry.as_table();
        s.level_zones.push_back({value(zone, "level_zones[].name").as_string()->get(),
                                 reals_of(value(zone, "level_zones[].lo")),
                                 reals_of(value(zone, "level_zones[].hi")),
                                 real_of(value(zone, "level_zones[].level")),
                                 real_of(value(zone, "level_zones[].ramp_time")),
                                 real_of(value(zone, "level_zones[].damping_time")),
                                 choice<LevelMeasure>(zone, "level_zones[].measure"),
                                 real_of(value(zone, "level_zones[].filter_time")),
                                 choice<LevelRole>(zone, "level_zones[].role"),
                                 value(zone, "level_zones[].sensor").as_string()->get(),
                                 real_of(value(zone, "level_zones[].sensor_time")),
                                 choice<LevelSensorTrim>(zone, "level_zones[].sensor_trim")});
      }
    }
    if (const toml::node* outlets = root_.get("outlets")) {
      for (const auto& entry : *outlets->as_array()) {
        const toml::table* outlet = entry.as_table();
        s.outlets.push_back({value(outlet, "outlets[].name").as_string()->get(),
                             reals_of(value(outlet, "outlets[].lo")),
                             reals_of(value(outlet, "outlets[].hi")),
                             choice<OutletPressure>(outlet, "outlets[].pressure")});
      }
    }
    if (const toml::node* gauges = root_.get("level_gauges")) {
      for (const auto& entry : *gauges->as_array()) {
        const toml::table* gauge = entry.as_table();
        s.level_gauges.push_back({value(gauge, "level_gauges[].name").as_string()->get(),
                                  real_of(value(gauge, "level_gauges[].x")),
                                  real_of(value(gauge, "level_gauges[].width")),
                                  choice<LevelMeasure>(gauge, "level_gauges[].measure")});
      }
    }
    const toml::table* markers = section("markers");
    if (const toml::node* v = markers ? markers->get("spacing") : nullptr)
      s.markers.spacing = real_of(*v);
    s.markers.porous = static_cast<int>(value(markers, "markers.porous").as_integer()->get());
    s.markers.interpolation = choice<MarkerInterpolation>(markers, "markers.interpolation");
    s.markers.gradient = choice<MarkerGradient>(markers, "markers.gradient");
    s.markers.criterion = choice<PipingCriterion>(markers, "markers.criterion");
    if (const toml::node* v = markers ? markers->get("specific_gravity") : nullptr)
      s.markers.specific_gravity = real_of(*v);
    if (const toml::node* v = markers ? markers->get("min_prism_depth") : nullptr)
      s.markers.min_prism_depth = real_of(*v);
    s.markers.interval = real_of(value(markers, "markers.interval"));
    s.markers.averaging_time = real_of(value(markers, "markers.averaging_time"));
    if (const toml::node* gauges = root_.get("gauges")) {
      for (const auto& entry : *gauges->as_array()) {
        const toml::table* gauge = entry.as_table();
        s.gauges.push_back({value(gauge, "gauges[].name").as_string()->get(),
                            reals_of(value(gauge, "gauges[].position"))});
      }
    }
    return s;
  }

  // --- checks across keys ---

  const toml::node& node_at(const std::string& path) {
    // Paths of keys that may be absent resolve to their default, which is then quoted.
    if (const toml::node* node = toml::at_path(root_, path).node()) return *node;
    const std::size_t dot = path.rfind('.');
    std::string section_name = path.substr(0, path.find_first_of(".["));
    const SchemaKey* key = find_schema_key(section_name, path.substr(dot + 1));
    if (!key) throw std::logic_error("scene schema has no key " + path);
    return value_or_default(nullptr, *key);
  }

  // "domain.lo = [0.0, 0.0]" for quoting another key in a message, "--set ..." if overridden.
  std::string reference(const std::string& path) {
    return (overridden_.contains(path) ? "--set " : "") + path + " = " + written(node_at(path));
  }

  bool inside_domain(const Scene& s, const std::vector<double>& point, double eps) const {
    for (int d = 0; d < s.dim; ++d)
      if (point[d] < s.domain_lo[d] - eps || point[d] > s.domain_hi[d] + eps) return false;
    return true;
  }

  std::string inside_text() {
    return "must lie inside the domain (" + reference("domain.lo") + ", " + reference("domain.hi") +
           ")";
  }

  // "porous[1].lo = [0.2, 0.0], porous[1].hi = [0.5, 0.1]" for naming a region in a message.
  std::string region_reference(const std::string& prefix, const Region& region) {
    if (region.shape == Region::Shape::polygon) return reference(prefix + ".vertices");
    return reference(prefix + ".lo") + ", " + reference(prefix + ".hi");
  }

  // Checks of one [[fluid]] or [[porous]] entry; prefix is "fluid[0]".
  void check_region(const Scene& s, const Region& region, const std::string& prefix) {
    const double eps = 1e-9 * s.dx; // coordinates on the domain boundary count as inside
    const std::string inside = inside_text();
    if (region.shape == Region::Shape::box) {
      for (int d = 0; d < s.dim; ++d)
        if (!(region.hi[d] > region.lo[d]))
          fail(prefix + ".hi", &node_at(prefix + ".hi"),
               "must be greater than lo = " + written(node_at(prefix + ".lo")) +
                   " in every direction");
      if (!inside_domain(s, region.lo, eps)) fail(prefix + ".lo", &node_at(prefix + ".lo"), inside);
      if (!inside_domain(s, region.hi, eps)) fail(prefix + ".hi", &node_at(prefix + ".hi"), inside);
      for (int d = 0; d < s.dim; ++d) {
        const auto [first, last] = lattice_span(region.lo[d], region.hi[d], s.domain_lo[d], s.dx);
        if (first > last)
          fail(prefix, nullptr,
               "empty region: lo = " + written(node_at(prefix + ".lo")) +
                   ", hi = " + written(node_at(prefix + ".hi")) +
                   " contains no lattice point domain.lo + (i + 1/2) dx for " +
                   reference("discretisation.dx"));
      }
    } else {
      const std::string path = prefix + ".vertices";
      for (std::size_t k = 0; k < region.vertices.size(); ++k) {
        const auto& v = region.vertices[k];
        std::vector<double> point = s.domain_lo; // a 3D vertex is (x, z): any y inside
        point.front() = v[0], point.back() = v[1];
        if (!inside_domain(s, point, eps))
          fail(path, &node_at(path), "vertex " + std::to_string(k) + " " + inside);
      }
      // Relative to the bounding box (region_of's), so collinear points read as zero area at
      // any scale.
      const double box_area =
          (region.hi.front() - region.lo.front()) * (region.hi.back() - region.lo.back());
      if (!(box_area > 0) || !(polygon_area(region.vertices) > 1e-12 * box_area))
        fail(path, &node_at(path), "polygon must enclose a non-zero area");
      if (!polygon_has_lattice_point(region.vertices, section_of(s.domain_lo), s.dx))
        fail(prefix, nullptr,
             "empty region: vertices = " + written(node_at(path)) +
                 " enclose no lattice point domain.lo + (i + 1/2) dx for " +
                 reference("discretisation.dx"));
    }
  }

  void check_geometry(const Scene& s) {
    for (int d = 0; d < s.dim; ++d)
      if (!(s.domain_hi[d] > s.domain_lo[d]))
        fail("domain.hi", &node_at("domain.hi"),
             "must be greater than " + reference("domain.lo") + " in every direction");

    for (std::size_t i = 0; i < s.fluid.size(); ++i)
      check_region(s, s.fluid[i], "fluid[" + std::to_string(i) + "]");
    for (std::size_t i = 0; i < s.porous.size(); ++i) {
      const std::string prefix = "porous[" + std::to_string(i) + "]";
      check_region(s, s.porous[i].region, prefix);
      // A point cannot have two porosities. Overlap with fluid regions is fine: that is where
      // the pore water is, and a dry part of a mound is allowed too.
      for (std::size_t j = 0; j < i; ++j) {
        const std::string other = "porous[" + std::to_string(j) + "]";
        if (regions_overlap(s.porous[j].region, s.porous[i].region, s.domain_lo, s.dx))
          fail(prefix, nullptr,
               "overlaps " + other + " (" + region_reference(prefix, s.porous[i].region) + "; " +
                   region_reference(other, s.porous[j].region) +
                   "): porous regions must not overlap");
      }
    }

    const double eps = 1e-9 * s.dx; // coordinates on the domain boundary count as inside
    const std::string inside = inside_text();
    std::map<std::string, std::size_t> first_probe;
    for (std::size_t i = 0; i < s.probes.size(); ++i) {
      const std::string prefix = "probes[" + std::to_string(i) + "]";
      if (!inside_domain(s, s.probes[i].position, eps))
        fail(prefix + ".position", &node_at(prefix + ".position"), inside);
      const auto [it, fresh] = first_probe.emplace(s.probes[i].name, i);
      if (!fresh)
        fail(prefix + ".name", &node_at(prefix + ".name"),
             "duplicate probe name (also probes[" + std::to_string(it->second) + "].name)");
    }
  }

  // Solids, level zones and gauges, level gauges, markers.
  void check_flume(const Scene& s) {
    const double eps = 1e-9 * s.dx;
    const std::string inside = inside_text();
    for (std::size_t i = 0; i < s.solids.size(); ++i)
      check_region(s, s.solids[i], "solids[" + std::to_string(i) + "]");

    std::set<std::string> names;
    for (std::size_t i = 0; i < s.level_zones.size(); ++i) {
      const LevelZone& z = s.level_zones[i];
      const std::string prefix = "level_zones[" + std::to_string(i) + "]";
      for (int d = 0; d < s.dim; ++d)
        if (!(z.hi[d] > z.lo[d]))
          fail(prefix + ".hi", &node_at(prefix + ".hi"),
               "must be greater than lo = " + written(node_at(prefix + ".lo")) +
                   " in every direction");
      if (!inside_domain(s, z.lo, eps)) fail(prefix + ".lo", &node_at(prefix + ".lo"), inside);
      if (!inside_domain(s, z.hi, eps)) fail(prefix + ".hi", &node_at(prefix + ".hi"), inside);
      const int up = s.dim - 1;
      if (!(z.level > z.lo[up] && z.level < z.hi[up]))
        fail(prefix + ".level", &node_at(prefix + ".level"),
             "must lie inside the zone's height (" + reference(prefix + ".lo") + ", " +
                 reference(prefix + ".hi") + ")");
      if (!names.insert(z.name).second)
        fail(prefix + ".name", &node_at(prefix + ".name"), "duplicate level zone name");
    }
    names.clear();
    for (std::size_t i = 0; i < s.outlets.size(); ++i) {
      const Outlet& o = s.outlets[i];
      const std::string prefix = "outlets[" + std::to_string(i) + "]";
      for (int d = 0; d < s.dim; ++d)
        if (!(o.hi[d] > o.lo[d]))
          fail(prefix + ".hi", &node_at(prefix + ".hi"),
               "must be greater than lo = " + written(node_at(prefix + ".lo")) +
                   " in every direction");
      if (!inside_domain(s, o.lo, eps)) fail(prefix + ".lo", &node_at(prefix + ".lo"), inside);
      if (!inside_domain(s, o.hi, eps)) fail(prefix + ".hi", &node_at(prefix + ".hi"), inside);
      // The rows above the face read a kernel support below it: a thinner buffer leaves them a
      // cut-off support, the free surface the outlet is there to remove.
      const int up = s.dim - 1;
      const double support = 2.0 * s.h_over_dx * s.dx;
      if (o.hi[up] - o.lo[up] < support - eps)
        fail(prefix + ".hi", &node_at(prefix + ".hi"),
             "the buffer must be at least a kernel support (2 h = " + format_number(support) +
                 " m) high; it is " + format_number(o.hi[up] - o.lo[up]) + " m");
      if (!names.insert(o.name).second)
        fail(prefix + ".name", &node_at(prefix + ".name"), "duplicate outlet name");
    }
    names.clear();
    for (std::size_t i = 0; i < s.level_gauges.size(); ++i) {
      const LevelGauge& g = s.level_gauges[i];
      const std::string prefix = "level_gauges[" + std::to_string(i) + "]";
      const double half = 0.5 * (g.width > 0 ? g.width : 4.0 * s.dx);
      if (g.x - half < s.domain_lo[0] - eps || g.x + half > s.domain_hi[0] + eps)
        fail(prefix + ".x", &node_at(prefix + ".x"),
             "the gauge's column (width " + format_number(2 * half) + " m) " + inside);
      if (!names.insert(g.name).second)
        fail(prefix + ".name", &node_at(prefix + ".name"), "duplicate level gauge name");
    }
    for (std::size_t i = 0; i < s.level_zones.size(); ++i) {
      const std::string& sensor = s.level_zones[i].sensor;
      if (sensor.empty() || names.contains(sensor)) continue;
      const std::string key = "level_zones[" + std::to_string(i) + "].sensor";
      std::string known;
      for (const LevelGauge& g : s.level_gauges)
        known += (known.empty() ? "" : ", ") + g.name;
      fail(key, &node_at(key),
           "no [[level_gauges]] entry of that name (the scene's: " +
               (known.empty() ? std::string("none") : known) + ")");
    }

    if (!s.has_markers()) return;
    if (!s.markers.specific_gravity)
      fail("markers.specific_gravity", nullptr,
           "missing required key with [markers] spacing or [[gauges]] (float, > 1): the "
           "critical gradient needs it");
    if (s.markers.spacing && static_cast<std::size_t>(s.markers.porous) >= s.porous.size())
      fail("markers.porous", &node_at("markers.porous"),
           "no such porous region (the scene has " + std::to_string(s.porous.size()) +
               " [[porous]] entries)");
    if (s.markers.spacing && s.markers.min_prism_depth) {
      // No marker of a region lower than the least depth could have a prism reading.
      const Region& r = s.porous[s.markers.porous].region;
      const double height = r.hi[s.dim - 1] - r.lo[s.dim - 1];
      if (!(*s.markers.min_prism_depth < height))
        fail("markers.min_prism_depth", &node_at("markers.min_prism_depth"),
             "must be less than the height of porous[" + std::to_string(s.markers.porous) + "] (" +
                 format_number(height) + " m): no marker would have a prism reading");
    }
    names.clear();
    for (std::size_t i = 0; i < s.gauges.size(); ++i) {
      const std::string prefix = "gauges[" + std::to_string(i) + "]";
      const auto& x = s.gauges[i].position;
      bool in_porous = false;
      for (const PorousRegion& p : s.porous)
        in_porous = in_porous || region_holds(p.region, x);
      if (!in_porous)
        fail(prefix + ".position", &node_at(prefix + ".position"),
             "must lie inside a porous region (its porosity sets the critical gradient)");
      if (!names.insert(s.gauges[i].name).second)
        fail(prefix + ".name", &node_at(prefix + ".name"), "duplicate gauge name");
    }
  }

  static bool region_holds(const Region& r, const std::vector<double>& x) {
    if (r.shape == Region::Shape::box) {
      for (std::size_t d = 0; d < x.size(); ++d)
        if (x[d] < r.lo[d] || x[d] > r.hi[d]) return false;
      return true;
    }
    bool inside = false;
    const auto& v = r.vertices;
    for (std::size_t a = 0, b = v.size() - 1; a < v.size(); b = a++)
      if ((v[a][1] > x[1]) != (v[b][1] > x[1]) &&
          x[0] < (v[b][0] - v[a][0]) * (x[1] - v[a][1]) / (v[b][1] - v[a][1]) + v[a][0])
        inside = !inside;
    return inside;
  }

  void check_walls(const Scene& s) {
    for (const std::string& face : s.wall_faces) {
      const int direction = face[0] - 'x';
      if (direction >= s.dim)
        fail("walls.faces", &node_at("walls.faces"),
             "face " + quoted(face) + " needs scene.dimension = 3");
      if (s.periodic[direction])
        fail("walls.faces", &node_at("walls.faces"),
             "face " + quoted(face) + " lies on a periodic direction (" +
                 reference("domain.periodic") + ")");
    }
  }

  // The cell-list search needs each periodic length to span 3 search radii (2h, widened by
  // eps^(-1/dim) for pore-water lattices), or a particle would meet a neighbor's two images.
  void check_periodic_lengths(const Scene& s) {
    double radius = 2.0 * s.h_over_dx * s.dx;
    if (s.mound_advection == MoundAdvection::pore)
      for (const PorousRegion& p : s.porous)
        radius = std::max(radius, 2.0 * s.h_over_dx * s.dx * std::pow(p.porosity, -1.0 / s.dim));
    for (int d = 0; d < s.dim; ++d) {
      const double length = s.domain_hi[d] - s.domain_lo[d];
      if (s.periodic[d] && length < 3.0 * radius)
        fail("domain.periodic", &node_at("domain.periodic"),
             std::string("the periodic length along ") + "xyz"[d] + ", " + format_number(length) +
                 " m, is under 3 neighbor-search radii (3 x " + format_number(radius) +
                 " m at discretisation.dx = " + format_number(s.dx) +
                 "); lower dx or lengthen the domain");
    }
  }

  // Remeshing puts particles back on the lattice of a box they fill: no surface, walls or
  // porous lattice to keep (the fluid's filling the box is checked when it is built).
  void check_remeshing(const Scene& s) {
    if (s.remeshing == Remeshing::none) return;
    for (int d = 0; d < s.dim; ++d)
      if (!s.periodic[d])
        fail("solver.remeshing", &node_at("solver.remeshing"),
             std::string("remeshing needs a box periodic in every direction; domain.periodic is "
                         "false along ") +
                 "xyz"[d]);
    if (!s.porous.empty())
      fail("solver.remeshing", &node_at("solver.remeshing"),
           "remeshing onto one lattice does not keep porous regions' water; remove [[porous]] "
           "or use remeshing = \"none\"");
  }

  void check_particle_count(const Scene& s) {
    const ParticleEstimate estimate = estimate_particles(s);
    if (estimate.total() > static_cast<double>(s.max_particles))
      fail("output.max_particles", &node_at("output.max_particles"),
           particle_estimate_text(estimate));
  }

  void check_time_step(const Scene& s) {
    if (!s.dt) return;
    const double h = s.h_over_dx * s.dx;
    double g = 0.0;
    for (double component : s.gravity)
      g += component * component;
    g = std::sqrt(g);
    if (g > 0) {
      const double limit = s.force_number * std::sqrt(h / g);
      if (*s.dt > limit)
        fail("time.dt", &node_at("time.dt"),
             "unstable dt: above the force limit force_number * sqrt(h / |g|) = " +
                 short_number(limit) + " s");
    }
    // With the artificial viscosity C h U, U as the run takes it: time.velocity_scale, or
    // sqrt(2 |g| H) with H the height of the fluid regions (the run measures its particles').
    double nu = s.nu;
    if (s.artificial_viscosity > 0) {
      double lo = 1e300, hi = -1e300;
      for (const Region& r : s.fluid) {
        if (r.shape == Region::Shape::box) {
          lo = std::min(lo, r.lo.back());
          hi = std::max(hi, r.hi.back());
        } else {
          for (const auto& v : r.vertices) {
            lo = std::min(lo, v[1]);
            hi = std::max(hi, v[1]);
          }
        }
      }
      double U = s.velocity_scale ? *s.velocity_scale : std::sqrt(2.0 * g * (hi - lo));
      if (!(U > 0)) U = 1.0;
      nu += s.artificial_viscosity * h * U;
    }
    if (nu > 0) {
      const double limit = s.viscous_number * h * h / nu;
      if (*s.dt > limit)
        fail("time.dt", &node_at("time.dt"),
             "unstable dt: above the viscous limit viscous_number * h^2 / nu = " +
                 short_number(limit) + " s" +
                 (s.artificial_viscosity > 0
                      ? " (nu with the artificial viscosity: " + short_number(nu) + " m2/s)"
                      : ""));
    }
  }

  const toml::table& root_;
  std::string file_;
  const SourceTexts& texts_;
  std::set<std::string, std::less<>> overridden_; // key paths set by --set, named as such
  int dim_ = 2;
  std::deque<toml::table> defaults_;     // parsed defaults; deque keeps references stable
  const SchemePreset* scheme_ = nullptr; // solver.scheme's preset, once [solver] is read
};

// ---------------------------------------------------------------------------------------------
// Files, syntax and overrides

toml::table parse_toml(const std::string& text, const std::string& file) {
  try {
    return toml::parse(std::string_view(text), std::string_view(file));
  } catch (const toml::parse_error& error) {
    const auto& where = error.source().begin;
    std::string message = file + ":" + std::to_string(where.line) + ":" +
                          std::to_string(where.column) +
                          ": syntax error: " + std::string(error.description());
    std::replace(message.begin(), message.end(), '\n', ' ');
    throw SceneError(message);
  }
}

std::string read_scene_file(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) throw SceneError(path + ": cannot read scene file (" + std::strerror(errno) + ")");
  std::string text;
  char buffer[65536];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, file)) > 0)
    text.append(buffer, n);
  const bool failed = std::ferror(file) != 0;
  const int error = errno; // a directory opens but fails to read (EISDIR)
  std::fclose(file);
  if (failed) throw SceneError(path + ": cannot read scene file (" + std::strerror(error) + ")");
  return text;
}

std::string_view trim(std::string_view text) {
  const auto begin = text.find_first_not_of(" \t");
  if (begin == std::string_view::npos) return {};
  return text.substr(begin, text.find_last_not_of(" \t") - begin + 1);
}

// Applies one "key.path=value" to the document; remembers the value text for messages.
void apply_override(toml::table& root, const std::string& override_text, const std::string& file,
                    SourceTexts& texts, std::set<std::string, std::less<>>& overridden) {
  const std::size_t eq = override_text.find('=');
  const std::string key_path(trim(std::string_view(override_text).substr(0, eq)));
  auto fail = [&](const std::string& what) {
    std::string message = file + ": --set " + key_path + ": " + what;
    std::replace(message.begin(), message.end(), '\n', ' ');
    throw SceneError(message);
  };
  if (eq == std::string::npos) fail("expected key.path=value");

  const std::size_t dot = key_path.find('.');
  const std::string section_name = key_path.substr(0, key_path.find_first_of(".["));
  const SchemaSection* section = find_schema_section(section_name);
  if (!section) fail("unknown key (allowed sections: " + allowed_sections() + ")");
  if (section->array_of_tables)
    fail("entries of " + section_header(*section) + " cannot be overridden");
  const std::string name = dot == std::string::npos ? "" : key_path.substr(dot + 1);
  const SchemaKey* key = find_schema_key(section_name, name);
  if (!key)
    fail("unknown key (allowed in " + section_header(*section) + ": " + allowed_keys(section_name) +
         ")");

  const std::string value_text(trim(std::string_view(override_text).substr(eq + 1)));
  const std::string source = "--set " + key_path;
  const std::string snippet = "v = " + value_text;
  std::optional<toml::table> parsed;
  std::string syntax_problem;
  try {
    parsed = toml::parse(std::string_view(snippet), std::string_view(source));
    if (parsed->size() != 1 || !parsed->contains("v")) {
      parsed.reset();
      syntax_problem = "more than one value";
    }
  } catch (const toml::parse_error& error) {
    syntax_problem = std::string(error.description());
  }
  // String keys take a bare word: --set ppe.backend=cg_jacobi.
  const bool bare_string =
      key->type == SchemaType::string && (!parsed || !parsed->get("v")->is_string());
  if (!parsed && !bare_string)
    fail(value_text.empty() ? "missing value after '='"
                            : "value " + value_text + " is not TOML (" + syntax_problem + ")");
  texts[source] = snippet;

  toml::node* existing = root.get(section_name);
  if (existing && !existing->is_table())
    fail("[" + section_name + "] in the scene file is not a table");
  if (!existing) root.insert(section_name, toml::table{});
  toml::table& table = *root.get(section_name)->as_table();
  if (bare_string) {
    table.insert_or_assign(name, value_text);
  } else {
    // Moving (not copying) keeps the node's source region, so messages quote the value as given.
    parsed->get("v")->visit([&](auto& node) { table.insert_or_assign(name, std::move(node)); });
  }
  overridden.insert(section_name + "." + name);
}

std::string comment_safe(const std::string& text) {
  std::string out = text;
  std::replace_if(
      out.begin(), out.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
  return out;
}

} // namespace

// A lattice estimate: the exact count is known only after filling, which is what it avoids.
ParticleEstimate estimate_particles(const Scene& s) {
  ParticleEstimate e;
  for (const Region& region : s.fluid) {
    if (region.shape == Region::Shape::box) {
      double cells = 1.0;
      for (int d = 0; d < s.dim; ++d)
        cells *= (region.hi[d] - region.lo[d]) / s.dx;
      e.fluid += cells;
    } else {
      const double across = s.dim == 3 ? (s.domain_hi[1] - s.domain_lo[1]) / s.dx : 1.0;
      e.fluid += across * polygon_area(region.vertices) / (s.dx * s.dx);
    }
  }
  // With pore-velocity advection, water inside a porous region sits at porosity times the
  // open-water density. Porous regions do not overlap each other, so each fluid-porous
  // overlap is taken off once. (Darcy-velocity advection: one lattice throughout.)
  if (s.mound_advection == MoundAdvection::pore)
    for (const Region& region : s.fluid)
      for (const PorousRegion& p : s.porous)
        e.fluid -= (1.0 - p.porosity) * common_cells(region, p.region, s.domain_lo, s.dx);
  e.fluid = std::max(e.fluid, 0.0); // lattice counts of polygon overlaps can exceed their area
  // Automatic wall depth: enough layers to fill a kernel support of radius 2h.
  const double layers = s.wall_layers > 0 ? s.wall_layers : std::ceil(2.0 * s.h_over_dx - 1e-9);
  for (const std::string& face : s.wall_faces) {
    const int direction = face[0] - 'x';
    double cells = layers;
    for (int d = 0; d < s.dim; ++d)
      if (d != direction) cells *= (s.domain_hi[d] - s.domain_lo[d]) / s.dx + 2.0 * layers;
    e.walls += cells;
  }
  return e;
}

void check_particle_limit(const Scene& scene, long limit, const std::string& limit_name) {
  const ParticleEstimate estimate = estimate_particles(scene);
  if (estimate.total() > static_cast<double>(limit))
    throw SceneError(scene.source_path + ": " + limit_name + " = " + std::to_string(limit) + ": " +
                     particle_estimate_text(estimate));
}

Scene parse_scene(const std::string& text, const std::string& source_path) {
  const toml::table root = parse_toml(text, source_path);
  const SourceTexts texts{{source_path, text}};
  Scene scene = SceneReader(root, source_path, texts, {}).read();
  scene.text = text;
  return scene;
}

Scene load_scene(const std::string& path) {
  return parse_scene(read_scene_file(path), path);
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  return parse_scene(read_scene_file(path), path, overrides);
}

Scene parse_scene(const std::string& text, const std::string& path,
                  const std::vector<std::string>& overrides) {
  if (overrides.empty()) return parse_scene(text, path);
  toml::table root = parse_toml(text, path);
  SourceTexts texts{{path, text}};
  std::set<std::string, std::less<>> overridden;
  for (const std::string& override_text : overrides)
    apply_override(root, override_text, path, texts, overridden);

  Scene scene = SceneReader(root, path, texts, overridden).read();
  std::string header = "# " + path + " with overrides:";
  for (const std::string& override_text : overrides)
    header += " --set " + comment_safe(override_text);
  scene.text = header + "\n" + document_text(root);
  return scene;
}

} // namespace seep
