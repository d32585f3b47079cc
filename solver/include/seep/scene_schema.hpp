// The scene-file schema: one entry per key path. The parser validates against this table and
// docs/scenes.md is rendered from it, so the documentation and the checks cannot drift apart.
#pragma once

#include "seep/scene_choices.hpp"

#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace seep {

/// What a key holds. "dim" vectors have exactly scene.dimension elements.
enum class SchemaType {
  real,        // float; an integer is accepted too
  integer,     // integer only
  string,      // string
  boolean,     // true | false
  real_vector, // float[dim]
  bool_vector, // bool[dim]
  string_list, // array of strings, any length
  point_list,  // [[x, y], ...], at least 3 points (polygons: x and the vertical)
};

enum class Presence {
  required,    // must be written
  defaulted,   // default_value is used when absent
  optional,    // absent means "unset" (std::optional in Scene)
  conditional, // required when required_when holds, forbidden otherwise
};

/// Closed or open interval; infinite bounds mean "no bound". Applies to every number of a vector.
struct SchemaRange {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
};

struct SchemaKey {
  std::string_view path; // "solver.alpha"; entries of [[fluid]] are "fluid[].lo"
  SchemaType type = SchemaType::real;
  std::string_view unit; // SI unit, "-" when dimensionless or not a quantity
  Presence presence = Presence::defaulted;
  std::string_view default_value;    // TOML text; in 2D when default_value_3d is set
  std::string_view default_value_3d; // TOML text in 3D, "" when the default does not depend on it
  SchemaRange range;                 // numbers only
  // Allowed strings (or integers, as text); empty: any. A choice key's are its enum's names
  // (choice_names, scene_choices.hpp), so what the parser accepts is what it can read.
  std::vector<std::string_view> choices;
  std::string_view pattern;       // ECMAScript regex a string must match; empty: any
  std::string_view required_when; // conditional keys: `sibling = "value"`
  std::string_view description;   // one line

  std::string_view section() const; // "solver", "fluid"
  std::string_view name() const;    // "alpha", "lo"
};

struct SchemaSection {
  std::string_view name;        // "solver", "fluid"
  bool array_of_tables = false; // written [[name]], addressed fluid[0].lo
  int min_count = 0;            // array sections: entries required
  std::string_view description; // one or two sentences
};

/// Constants of a named porous drag law (porous[].drag_law other than "custom"):
/// a = alpha_c nu (1-eps)^2/(eps^3 D50^2), b = beta_c (1-eps)/(eps^3 D50).
struct NamedDragLaw {
  DragConstants constants = DragConstants::irmay;
  double alpha_c = 0.0;
  double beta_c = 0.0;
};

/// irmay, ergun, van_gent; nullptr for custom.
const NamedDragLaw* find_drag_law(DragConstants constants);
const std::vector<NamedDragLaw>& named_drag_laws();

/// A named set of [solver] defaults (solver.scheme): the keys a scene leaves out take these
/// values instead of the schema's; keys it gives keep theirs.
struct SchemePreset {
  SchemePresetName scheme = SchemePresetName::robust;
  std::string_view description;
  std::vector<std::pair<std::string_view, std::string_view>> defaults; // key path, TOML text
};

/// "robust" (the schema's own defaults), "steady", "paper".
const SchemePreset& scheme_preset(SchemePresetName scheme);
const std::vector<SchemePreset>& scheme_presets();

/// Sections in file order; validation and docs follow this order.
const std::vector<SchemaSection>& scene_sections();

/// Every key of every section, in section order.
const std::vector<SchemaKey>& scene_schema();

/// Keys of one section, in table order.
std::vector<const SchemaKey*> schema_keys(std::string_view section);

/// nullptr when unknown.
const SchemaSection* find_schema_section(std::string_view section);
const SchemaKey* find_schema_key(std::string_view section, std::string_view name);

/// Type as shown in docs and messages: "float", "float[dim]", "string[]", ...
std::string schema_type_text(const SchemaKey& key);

/// What values are allowed, phrased to follow "must be": "> 0", "in [0, 1]", "one of ...";
/// empty when any value of the type is allowed.
std::string schema_allowed_text(const SchemaKey& key);

/// Shortest text that reads back to the same double ("0.01", "1e-08", "2").
std::string format_number(double value);

/// A complete, valid 2D example scene (shown in docs/scenes.md; a test parses it).
std::string_view scene_example_toml();

/// docs/scenes.md. Regenerate with `seepsph schema > docs/scenes.md`.
std::string scene_schema_markdown();

} // namespace seep
