// Every option of a solve, in one table: its name, type, default, range and
// one-line doc. The engine's option structs take their defaults from it; the
// VTK filter clamps its properties by it; the plugin XML is checked against
// it; hemirad.solve and the command line (with their help) are made from it
// (settingsTableJson()). Adding an option is one row here, then its use.
#pragma once

#include <array>
#include <cstdint>
#include <iterator>
#include <string>
#include <string_view>

#include "hemirad/estimator.h"
#include "hemirad/points.h"
#include "hemirad/strategy.h"

namespace hemirad {

enum class SettingKind : uint8_t {
  Integer,  ///< whole number in [minimum, maximum]
  Real,     ///< floating-point number in [minimum, maximum]
  Boolean,  ///< 0 or 1
  Choice,   ///< index into `choices`
  Text,     ///< a string (array names)
  IdList    ///< a list of cell ids (empty by default)
};

struct ChoiceList {
  const char* const* names = nullptr;
  uint32_t count = 0;
};

struct SettingSpec {
  const char* name;     ///< property and field-data name: "Rays"
  const char* keyword;  ///< hemirad.solve keyword; "--" + it with '-' for '_' on the command line
  SettingKind kind;
  double defaultValue;  ///< numbers, booleans (0/1), choices (index)
  double minimum;       ///< inclusive range of numbers (Integer, Real)
  double maximum;
  const char* defaultText;  ///< Text
  ChoiceList choices;       ///< Choice
  const char* group;  ///< property group: Sampling, Solver, Materials, Color, Glyphs, Resources
  bool advanced;      ///< shown only in the advanced property panel
  const char* unit;   ///< "" or the unit of the value (W/m^2, MiB, stops)
  const char* doc;    ///< one line
};

/// The rows of the table, in its order.
enum class Setting : uint8_t {
  Strategy,
  Subdivision,
  Allocation,
  MaxLevel,
  UniformFraction,
  DensityThreshold,
  PointSet,
  Estimator,
  DirectLight,
  ControlVariate,
  Rays,
  TargetError,
  ConvergenceThreshold,
  MaxIterations,
  Seed,
  Batches,
  NumberOfThreads,
  TwoSided,
  ReflectanceArrayName,
  EmissionArrayName,
  TemperatureArrayName,
  EmissivityArrayName,
  SurfaceIdArrayName,
  DefaultReflectance,
  GlyphPatchIds,
  GlyphCount,
  GlyphScale,
  MemoryLimit,
  Exposure,
  WhitePoint,
  WhiteBalance,
  SmoothShading,
  CreaseAngle,
  ViewFactors,
  ViewFactorRaysPerPatch,
  ViewFactorClosure,
  ViewFactorPatchIds,
  Count
};

inline constexpr const char* kSubdivisionNames[] = {"Regular", "Adaptive"};
inline constexpr const char* kAllocationNames[] = {"Projected", "PerLeaf"};
/// The ViewFactors setting: not computed, with the radiosity solve, or
/// alone (no radiosity arrays).
enum class ViewFactorMode : uint8_t { Off = 0, WithRadiosity = 1, Only = 2 };
inline constexpr const char* kViewFactorModeNames[] = {"Off", "WithRadiosity", "Only"};
/// 2^62: the most rays a solve may have (ray indices keep two spare bits).
inline constexpr double kMaxRays = 4611686018427387904.0;
/// An Integer maximum of this (2^63) means the largest int64 (2^63 - 1).
inline constexpr double kInt64Max = 9223372036854775808.0;

namespace detail {
template <size_t N>
constexpr ChoiceList choices(const char* const (&names)[N]) {
  return {names, static_cast<uint32_t>(N)};
}
template <size_t N>
constexpr ChoiceList choices(const std::array<const char*, N>& names) {
  return {names.data(), static_cast<uint32_t>(N)};
}
constexpr SettingSpec number(const char* name, const char* keyword, SettingKind kind, double def,
                             double lo, double hi, const char* group, bool advanced,
                             const char* unit, const char* doc) {
  return {name, keyword, kind, def, lo, hi, "", {}, group, advanced, unit, doc};
}
constexpr SettingSpec choice(const char* name, const char* keyword, ChoiceList list, double def,
                             const char* group, bool advanced, const char* doc) {
  return {name, keyword, SettingKind::Choice, def, 0.0, list.count - 1.0, "", list, group, advanced,
          "",   doc};
}
constexpr SettingSpec text(const char* name, const char* keyword, const char* def,
                           const char* group, bool advanced, const char* doc) {
  return {name, keyword, SettingKind::Text, 0, 0, 0, def, {}, group, advanced, "", doc};
}
}  // namespace detail

inline constexpr SettingSpec kSettings[] = {
    detail::choice("Strategy", "strategy", detail::choices(kStrategyNames),
                   static_cast<double>(Strategy::Uniform), "Sampling", false,
                   "how each patch's rays are spread over its hemisphere (see the strategy table)"),
    detail::choice("Subdivision", "subdivision", detail::choices(kSubdivisionNames), 1.0,
                   "Sampling", false,
                   "Regular: every triangle to MaxLevel, rays by score; Adaptive: split where the "
                   "criterion asks, equal rays per leaf"),
    detail::choice("Allocation", "allocation", detail::choices(kAllocationNames), 0.0, "Sampling",
                   true,
                   "Projected: each leaf's share times its mean cosine; PerLeaf: the paper's rule "
                   "as written"),
    detail::number("MaxLevel", "max_level", SettingKind::Integer, 3, 0, 8, "Sampling", false, "",
                   "deepest subdivision level (0: the four initial spherical triangles)"),
    detail::number("UniformFraction", "uniform_fraction", SettingKind::Real, 0.2, 0, 1, "Sampling",
                   false, "",
                   "share of each patch's rays spread as cosine sampling would, the rest by "
                   "visual complexity"),
    detail::number("DensityThreshold", "density_threshold", SettingKind::Real, 1, 0, 1e9,
                   "Sampling", true, "",
                   "LocalDensity/GlobalDensity, adaptive: split a triangle whose density exceeds "
                   "this"),
    detail::choice(
        "PointSet", "points", detail::choices(kPointSetNames),
        static_cast<double>(PointSetKind::Sobol), "Sampling", false,
        "where the rays' origins and directions come from: PseudoRandom (independent "
        "points) or Sobol (scrambled quasi-random points: fewer rays for the same error)"),
    detail::choice("Estimator", "estimator", detail::choices(kEstimatorNames),
                   static_cast<double>(EstimatorKind::Bidirectional), "Solver", false,
                   "how traced rays become received power: Shooting (where a ray lands) or "
                   "Bidirectional (a ray also brings the power of the patch it reaches back)"),
    detail::number("DirectLight", "direct_light", SettingKind::Boolean, 1, 0, 1, "Solver", false,
                   "",
                   "half of each batch's first shot as rays from the receivers to points on the "
                   "emitters (next event estimation), weighted against the emitters' own rays"),
    detail::number("ControlVariate", "control_variate", SettingKind::Boolean, 1, 0, 1, "Solver",
                   false, "",
                   "gather a field of each patch's unshot radiosity (capped) instead of shooting "
                   "it: each patch's rays bring back the field of what they meet"),
    detail::number("Rays", "rays", SettingKind::Integer, 1e6, 1, kMaxRays, "Solver", false, "",
                   "rays of the whole solve, hemisphere probes included (the error falls like "
                   "1/sqrt(Rays))"),
    detail::number("TargetError", "target_error", SettingKind::Real, 0, 0, 1, "Solver", false, "",
                   "area-weighted relative RMS error of Radiosity to reach (0.02: 2%), estimated "
                   "from the batches; rays are added until it is reached, Rays then being the "
                   "most the solve may spend (0: off, spend Rays)"),
    detail::number("ConvergenceThreshold", "threshold", SettingKind::Real, 1e-3, 0, 0.999, "Solver",
                   false, "",
                   "stop a batch when its unshot power falls below this fraction of the emitted "
                   "power (0: spend every ray)"),
    detail::number("MaxIterations", "max_iterations", SettingKind::Integer, 1000, 1, 16777215,
                   "Solver", true, "", "upper bound on shooting iterations per batch"),
    detail::number("Seed", "seed", SettingKind::Integer, 0, 0, kInt64Max, "Solver", false, "",
                   "seed of the random streams; a seed gives bitwise the same result on any "
                   "number of threads"),
    detail::number("Batches", "batches", SettingKind::Integer, 8, 2, 64, "Solver", true, "",
                   "independent solves the rays are split into, for RadiosityStdError"),
    detail::number("NumberOfThreads", "threads", SettingKind::Integer, 0, 0, 1024, "Resources",
                   true, "", "worker threads, 0: every core; never changes the result"),
    detail::number("TwoSided", "two_sided", SettingKind::Boolean, 0, 0, 1, "Materials", false, "",
                   "every patch a thin two-sided sheet: both faces emit, receive and reflect"),
    detail::text("ReflectanceArrayName", "reflectance_array", "Reflectance", "Materials", false,
                 "input cell array of diffuse reflectances in [0, 1) (1 or 3 components)"),
    detail::text("EmissionArrayName", "emission_array", "Emission", "Materials", false,
                 "input cell array of emitted exitance, W/m^2 (1 or 3 components)"),
    detail::text("TemperatureArrayName", "temperature_array", "Temperature", "Materials", false,
                 "input cell array of surface temperatures, K: grey-body mode with Emissivity "
                 "(Emission = Emissivity sigma T^4, Reflectance = 1 - Emissivity)"),
    detail::text("EmissivityArrayName", "emissivity_array", "Emissivity", "Materials", false,
                 "input cell array of grey-body emissivities in (0, 1] (absent with a "
                 "temperature array: 1, black)"),
    detail::text("SurfaceIdArrayName", "surface_array", "SurfaceId", "Materials", true,
                 "input integer cell array of surface ids (absent: surfaces from the mesh)"),
    detail::number("DefaultReflectance", "default_reflectance", SettingKind::Real, 0.5, 0, 0.999,
                   "Materials", false, "",
                   "reflectance of every patch when there is no reflectance array"),
    {"GlyphPatchIds",
     "glyph_patch_ids",
     SettingKind::IdList,
     0,
     0,
     kInt64Max,
     "",
     {},
     "Glyphs",
     false,
     "",
     "input cell ids whose hemispheres are drawn (empty: the GlyphCount most subdivided)"},
    detail::number("GlyphCount", "glyph_count", SettingKind::Integer, 4, 0, 100000, "Glyphs", false,
                   "", "hemispheres drawn when GlyphPatchIds is empty"),
    detail::number("GlyphScale", "glyph_scale", SettingKind::Real, 0.5, 0, 1e6, "Glyphs", false, "",
                   "glyph radius as a multiple of the patch size (sqrt of its area)"),
    detail::number("MemoryLimit", "memory_limit", SettingKind::Integer, 0, 0, kInt64Max,
                   "Resources", true, "MiB",
                   "memory the solve may use; refused before it starts when the estimate is "
                   "above (0: 3/4 of the physical memory)"),
    detail::number("Exposure", "exposure", SettingKind::Real, 0, -30, 30, "Color", false, "stops",
                   "RadiosityColor brightness (+1: twice as bright)"),
    detail::number("WhitePoint", "white_point", SettingKind::Real, 0, 0, 1e300, "Color", true,
                   "W/m^2",
                   "radiosity (luminance) shown as white in RadiosityColor (0: the 90th "
                   "percentile of the non-emitting patches)"),
    detail::number("WhiteBalance", "white_balance", SettingKind::Boolean, 1, 0, 1, "Color", true,
                   "",
                   "RadiosityColor divided by the emitters' mean colour, so the light looks white"),
    detail::number("SmoothShading", "smooth_shading", SettingKind::Boolean, 1, 0, 1, "Color", false,
                   "",
                   "point data Radiosity and RadiosityColor averaged (by area) over the patches "
                   "of one surface meeting at each point, for interpolated display (off: flat)"),
    detail::number("CreaseAngle", "crease_angle", SettingKind::Real, 30, 0, 180, "Color", false,
                   "degrees",
                   "smooth shading: patches of one surface whose normals differ by more than "
                   "this do not share their points' values (a crease)"),
    detail::choice("ViewFactors", "view_factor_mode", detail::choices(kViewFactorModeNames), 0.0,
                   "ViewFactors", false,
                   "view factors from the same kind of rays (the ViewFactors table of i, j, F_ij "
                   "and its standard error; ViewFactorRowSum and SkyViewFactor cell arrays): Off, "
                   "WithRadiosity (after the solve) or Only (no radiosity solve)"),
    detail::number("ViewFactorRaysPerPatch", "view_factor_rays", SettingKind::Integer, 4096, 2,
                   1099511627776.0, "ViewFactors", false, "",
                   "rays each patch traces for its row of view factors (the standard error falls "
                   "like 1/sqrt of it)"),
    detail::number("ViewFactorClosure", "view_factor_closure", SettingKind::Boolean, 0, 0, 1,
                   "ViewFactors", false, "",
                   "scale the factors so each row sums to what its rays did not lose (1 in a "
                   "closed enclosure; else 1 - SkyViewFactor - BackFaceViewFactor), keeping "
                   "reciprocity; reports the largest correction"),
    {"ViewFactorPatchIds",
     "view_factor_patches",
     SettingKind::IdList,
     0,
     0,
     kInt64Max,
     "",
     {},
     "ViewFactors",
     true,
     "",
     "input cell ids whose rows of view factors are computed (empty: every cell); rows computed "
     "alone are not made reciprocal"},
};
static_assert(std::size(kSettings) == static_cast<size_t>(Setting::Count),
              "one row of kSettings per Setting, in its order");

constexpr const SettingSpec& settingSpec(Setting s) { return kSettings[static_cast<size_t>(s)]; }

/// Whether the setting changes what a solve computes. The groups Color and
/// Glyphs only shape what is shown of a finished solve, and Resources
/// (NumberOfThreads: bitwise the same results on any number; MemoryLimit:
/// only refuses) neither: a filter may keep its solve when only these change.
constexpr bool settingShapesTheSolve(Setting s) {
  const std::string_view group = settingSpec(s).group;
  return group != "Color" && group != "Glyphs" && group != "Resources";
}

/// The default of a numeric, boolean or choice setting, as T (Choice: its
/// index; use it as the enum of the choice).
template <class T>
constexpr T settingDefault(Setting s) {
  return static_cast<T>(settingSpec(s).defaultValue);
}

/// The setting with this name or keyword (nullptr when none has it).
const SettingSpec* findSetting(std::string_view nameOrKeyword);
/// Whether `value` is a valid value of a numeric, boolean or choice setting
/// (within its range; an Integer, Boolean or Choice must also be whole).
bool inRange(Setting s, double value);
/// The value clamped to the setting's range (NaN stays NaN).
double clampSetting(Setting s, double value);
/// The same for whole numbers beyond 2^53 (Rays, Seed, MemoryLimit).
int64_t clampSetting(Setting s, int64_t value);
/// "Rays is 0; it must be in [1, 2^62]" for an invalid value (empty when valid).
std::string rangeError(Setting s, double value);
/// The same for a whole number, exact beyond 2^53 (an Integer setting or an
/// IdList's id): empty when clampSetting leaves it as it is.
std::string wholeRangeError(Setting s, int64_t value);
/// A number as the messages and the table print it: whole numbers in full,
/// 2^62 and 2^63-1 by name, others with 6 significant digits.
std::string formatSettingNumber(double value);

/// The settings table and the strategy table as JSON (for Python, the
/// command line's help and the tests of the plugin XML):
/// {"settings": [{"name", "keyword", "kind", "default", "minimum", "maximum",
///                "choices", "group", "advanced", "unit", "doc"}, ...],
///  "strategies": [{"name", "value", "subdivides", "doc"}, ...]}
/// "maximum" of an Integer that reaches int64's top is 9223372036854775807.
std::string settingsTableJson();

}  // namespace hemirad
