// The scene's choices as types: one enum per string key that takes one of a fixed set of names,
// and one table per enum pairing each value with its name. The parser reads names through the
// table, the schema lists the table's names as the key's choices (in the table's order, which
// docs/scenes.md shows) and records print the names back through it, so none of them can drift
// from the others and a misspelt name cannot get past the parser.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace seep {

template <class E> struct Choice {
  E value;
  std::string_view name; // as written in a scene file and in records
};

// --- the enums, by scene section; what each value does is the schema's description ---

enum class RegionShape { box, polygon };                     // fluid/porous/solids[].shape
enum class KernelType { cubic_spline, wendland_c2 };         // discretisation.kernel
enum class DragConstants { irmay, ergun, van_gent, custom }; // porous[].drag_law
enum class DragForm { paper, head_loss };                    // porous[].drag_form

// [solver]
enum class SchemePresetName { steady, robust, paper };
enum class SurfaceDetection { number_density, position_divergence, scan_region };
enum class PressureGradientForm { corrected, symmetric, difference };
enum class EddyViscosity { none, smagorinsky };
enum class ShiftingRule { none, fickian };
enum class ShiftedVelocity { kept, taylor };
enum class PorosityProfile { sharp, smoothed, smoothed_resistance };
enum class DragTreatment { implicit, explicit_ }; // explicit_: the name is a keyword
enum class AlphaAtJumps { off, on };
enum class NearSurface { off, compression, on };
enum class WallPressureModel { flux_rows, mirrored };
enum class WallContactRule { none, no_penetration };
enum class NegativePressure { allowed, clamped };
enum class WallFlux { radial, normal };
enum class ProjectionPositions { current, predicted };
enum class VelocityDivergence { plain, corrected };
enum class SurfacePressureCondition { zero, half_spacing };
enum class DensityRelaxationStep { step, nominal };
enum class LaplacianNormalisation { none, lattice };
enum class MoundAdvection { darcy, pore };
enum class TimeScheme { euler, midpoint };
enum class Remeshing { none, lattice };

enum class PpeBackend { cholmod, cg_jacobi, cg_ichol, amg_cg, amg_cg_fresh }; // ppe.backend

// level_zones[] and level_gauges[]
enum class LevelMeasure { volume, surface, fraction, hydraulic };
enum class LevelRole { inflow, outflow, both };
enum class LevelSensorTrim { integral, offset }; // level_zones[].sensor_trim

// [[outlets]]
enum class OutletPressure { extrapolated, zero };

// [markers]
enum class MarkerInterpolation { shepard, eq14 };
enum class MarkerGradient { symmetric, corrected };
enum class PipingCriterion { magnitude, upward, heave_prism };

// --- the names; found by argument-dependent lookup from the templates below ---

template <class E, std::size_t N> using ChoiceTable = std::array<Choice<E>, N>;

constexpr ChoiceTable<RegionShape, 2> choice_table(RegionShape) {
  return {{{RegionShape::box, "box"}, {RegionShape::polygon, "polygon"}}};
}
constexpr ChoiceTable<KernelType, 2> choice_table(KernelType) {
  return {{{KernelType::cubic_spline, "cubic_spline"}, {KernelType::wendland_c2, "wendland_c2"}}};
}
constexpr ChoiceTable<DragConstants, 4> choice_table(DragConstants) {
  return {{{DragConstants::irmay, "irmay"},
           {DragConstants::ergun, "ergun"},
           {DragConstants::van_gent, "van_gent"},
           {DragConstants::custom, "custom"}}};
}
constexpr ChoiceTable<DragForm, 2> choice_table(DragForm) {
  return {{{DragForm::paper, "paper"}, {DragForm::head_loss, "head_loss"}}};
}
constexpr ChoiceTable<SchemePresetName, 3> choice_table(SchemePresetName) {
  return {{{SchemePresetName::steady, "steady"},
           {SchemePresetName::robust, "robust"},
           {SchemePresetName::paper, "paper"}}};
}
constexpr ChoiceTable<SurfaceDetection, 3> choice_table(SurfaceDetection) {
  return {{{SurfaceDetection::number_density, "number_density"},
           {SurfaceDetection::position_divergence, "position_divergence"},
           {SurfaceDetection::scan_region, "scan_region"}}};
}
constexpr ChoiceTable<PressureGradientForm, 3> choice_table(PressureGradientForm) {
  return {{{PressureGradientForm::corrected, "corrected"},
           {PressureGradientForm::symmetric, "symmetric"},
           {PressureGradientForm::difference, "difference"}}};
}
constexpr ChoiceTable<EddyViscosity, 2> choice_table(EddyViscosity) {
  return {{{EddyViscosity::none, "none"}, {EddyViscosity::smagorinsky, "smagorinsky"}}};
}
constexpr ChoiceTable<ShiftingRule, 2> choice_table(ShiftingRule) {
  return {{{ShiftingRule::none, "none"}, {ShiftingRule::fickian, "fickian"}}};
}
constexpr ChoiceTable<ShiftedVelocity, 2> choice_table(ShiftedVelocity) {
  return {{{ShiftedVelocity::kept, "kept"}, {ShiftedVelocity::taylor, "taylor"}}};
}
constexpr ChoiceTable<PorosityProfile, 3> choice_table(PorosityProfile) {
  return {{{PorosityProfile::sharp, "sharp"},
           {PorosityProfile::smoothed, "smoothed"},
           {PorosityProfile::smoothed_resistance, "smoothed_resistance"}}};
}
constexpr ChoiceTable<DragTreatment, 2> choice_table(DragTreatment) {
  return {{{DragTreatment::implicit, "implicit"}, {DragTreatment::explicit_, "explicit"}}};
}
constexpr ChoiceTable<AlphaAtJumps, 2> choice_table(AlphaAtJumps) {
  return {{{AlphaAtJumps::off, "off"}, {AlphaAtJumps::on, "on"}}};
}
constexpr ChoiceTable<NearSurface, 3> choice_table(NearSurface) {
  return {{{NearSurface::off, "off"},
           {NearSurface::compression, "compression"},
           {NearSurface::on, "on"}}};
}
constexpr ChoiceTable<WallPressureModel, 2> choice_table(WallPressureModel) {
  return {{{WallPressureModel::flux_rows, "flux_rows"}, {WallPressureModel::mirrored, "mirrored"}}};
}
constexpr ChoiceTable<WallContactRule, 2> choice_table(WallContactRule) {
  return {{{WallContactRule::none, "none"}, {WallContactRule::no_penetration, "no_penetration"}}};
}
constexpr ChoiceTable<NegativePressure, 2> choice_table(NegativePressure) {
  return {{{NegativePressure::allowed, "allowed"}, {NegativePressure::clamped, "clamped"}}};
}
constexpr ChoiceTable<WallFlux, 2> choice_table(WallFlux) {
  return {{{WallFlux::radial, "radial"}, {WallFlux::normal, "normal"}}};
}
constexpr ChoiceTable<ProjectionPositions, 2> choice_table(ProjectionPositions) {
  return {
      {{ProjectionPositions::current, "current"}, {ProjectionPositions::predicted, "predicted"}}};
}
constexpr ChoiceTable<VelocityDivergence, 2> choice_table(VelocityDivergence) {
  return {{{VelocityDivergence::plain, "plain"}, {VelocityDivergence::corrected, "corrected"}}};
}
constexpr ChoiceTable<SurfacePressureCondition, 2> choice_table(SurfacePressureCondition) {
  return {{{SurfacePressureCondition::zero, "zero"},
           {SurfacePressureCondition::half_spacing, "half_spacing"}}};
}
constexpr ChoiceTable<DensityRelaxationStep, 2> choice_table(DensityRelaxationStep) {
  return {{{DensityRelaxationStep::step, "step"}, {DensityRelaxationStep::nominal, "nominal"}}};
}
constexpr ChoiceTable<LaplacianNormalisation, 2> choice_table(LaplacianNormalisation) {
  return {{{LaplacianNormalisation::none, "none"}, {LaplacianNormalisation::lattice, "lattice"}}};
}
constexpr ChoiceTable<MoundAdvection, 2> choice_table(MoundAdvection) {
  return {{{MoundAdvection::darcy, "darcy"}, {MoundAdvection::pore, "pore"}}};
}
constexpr ChoiceTable<TimeScheme, 2> choice_table(TimeScheme) {
  return {{{TimeScheme::euler, "euler"}, {TimeScheme::midpoint, "midpoint"}}};
}
constexpr ChoiceTable<Remeshing, 2> choice_table(Remeshing) {
  return {{{Remeshing::none, "none"}, {Remeshing::lattice, "lattice"}}};
}
constexpr ChoiceTable<PpeBackend, 5> choice_table(PpeBackend) {
  return {{{PpeBackend::cholmod, "cholmod"},
           {PpeBackend::cg_jacobi, "cg_jacobi"},
           {PpeBackend::cg_ichol, "cg_ichol"},
           {PpeBackend::amg_cg, "amg_cg"},
           {PpeBackend::amg_cg_fresh, "amg_cg_fresh"}}};
}
constexpr ChoiceTable<LevelMeasure, 4> choice_table(LevelMeasure) {
  return {{{LevelMeasure::volume, "volume"},
           {LevelMeasure::surface, "surface"},
           {LevelMeasure::fraction, "fraction"},
           {LevelMeasure::hydraulic, "hydraulic"}}};
}
constexpr ChoiceTable<LevelRole, 3> choice_table(LevelRole) {
  return {
      {{LevelRole::inflow, "inflow"}, {LevelRole::outflow, "outflow"}, {LevelRole::both, "both"}}};
}
constexpr ChoiceTable<LevelSensorTrim, 2> choice_table(LevelSensorTrim) {
  return {{{LevelSensorTrim::integral, "integral"}, {LevelSensorTrim::offset, "offset"}}};
}
constexpr ChoiceTable<OutletPressure, 2> choice_table(OutletPressure) {
  return {{{OutletPressure::extrapolated, "extrapolated"}, {OutletPressure::zero, "zero"}}};
}
constexpr ChoiceTable<MarkerInterpolation, 2> choice_table(MarkerInterpolation) {
  return {{{MarkerInterpolation::shepard, "shepard"}, {MarkerInterpolation::eq14, "eq14"}}};
}
constexpr ChoiceTable<MarkerGradient, 2> choice_table(MarkerGradient) {
  return {{{MarkerGradient::symmetric, "symmetric"}, {MarkerGradient::corrected, "corrected"}}};
}
constexpr ChoiceTable<PipingCriterion, 3> choice_table(PipingCriterion) {
  return {{{PipingCriterion::magnitude, "magnitude"},
           {PipingCriterion::upward, "upward"},
           {PipingCriterion::heave_prism, "heave_prism"}}};
}

// --- name <-> value ---

template <class E, std::size_t N> constexpr bool in_declaration_order(const ChoiceTable<E, N>& t) {
  for (std::size_t i = 0; i < N; ++i)
    if (static_cast<std::size_t>(t[i].value) != i) return false;
  return true;
}

/// Every value of E with its name, in the schema's order.
template <class E> constexpr auto choices_of() {
  constexpr auto table = choice_table(E{});
  // Each value once, in the enum's order (the schema's): none left without a name.
  static_assert(in_declaration_order(table), "a choice table skips or repeats a value");
  return table;
}

/// The value's name as a scene writes it ("ergun").
template <class E> constexpr std::string_view choice_name(E value) {
  for (const auto& c : choices_of<E>())
    if (c.value == value) return c.name;
  return "?"; // a value outside the enum's list: a cast gone wrong
}

/// The same as a std::string, for building record and file names.
template <class E> std::string name_of(E value) {
  return std::string(choice_name(value));
}

/// The value of a name; empty for a name that is not one of E's.
template <class E> constexpr std::optional<E> choice_from_name(std::string_view name) {
  for (const auto& c : choices_of<E>())
    if (c.name == name) return c.value;
  return std::nullopt;
}

/// The names alone, in order: the schema's choices of the key that E types.
template <class E> std::vector<std::string_view> choice_names() {
  std::vector<std::string_view> names;
  for (const auto& c : choices_of<E>())
    names.push_back(c.name);
  return names;
}

} // namespace seep
