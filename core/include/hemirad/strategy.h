// The strategy table: every way of spreading a patch's rays over its
// hemisphere, with its user-visible name and its factory. The settings
// table (settings.h) takes its Strategy choices from here, and
// makeSampler() is the only place that turns a strategy into a sampler.
// Adding a strategy: its criterion (or sampler) in new files, then one row.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string_view>
#include <utility>

#include "hemirad/table.h"

namespace hemirad {

class Criterion;
class Sampler;
struct CriterionOptions;
struct HemisphereOptions;

/// Values are stable: the filter's Strategy property and the plugin XML use them.
enum class Strategy : uint8_t {
  Uniform = 0,
  LocalDensity = 1,
  GlobalDensity = 2,
  GlobalDensityDynamic = 3,
  VisibleSurface = 4,
  VisibleSurfaceNeighbours = 5,
  VisibleSurfaceDynamic = 6,
  Auto = 7
};

struct StrategySpec;
using CriterionFactory = std::unique_ptr<Criterion> (*)(const CriterionOptions&);
using SamplerFactory = std::unique_ptr<Sampler> (*)(const StrategySpec&, const CriterionOptions&,
                                                    const HemisphereOptions&);

struct StrategySpec {
  Strategy id;
  const char* name;            ///< user-visible (ARCHITECTURE.md)
  SamplerFactory sampler;      ///< builds the sampler
  CriterionFactory criterion;  ///< the visual-complexity criterion; nullptr: no subdivision
  bool readsSubdivision;       ///< the criterion honours Subdivision (Regular / Adaptive)
  bool observes;               ///< steered by what earlier iterations' rays reached (2.4)
  const char* paper;           ///< section of the paper it implements ("" for HemiRad's own)
  const char* doc;             ///< one line
};

// The samplers a row can name (strategy.cpp).
/// Plain cosine-weighted sampling (UniformSampler).
std::unique_ptr<Sampler> makeCosineSampler(const StrategySpec&, const CriterionOptions&,
                                           const HemisphereOptions&);
/// HemisphereSampler over the row's criterion.
std::unique_ptr<Sampler> makeHemisphereSampler(const StrategySpec&, const CriterionOptions&,
                                               const HemisphereOptions&);
/// DynamicHemisphereSampler (section 2.4's steering) over the row's criterion.
std::unique_ptr<Sampler> makeDynamicHemisphereSampler(const StrategySpec&, const CriterionOptions&,
                                                      const HemisphereOptions&);

// The criteria (criteria.h documents each).
std::unique_ptr<Criterion> makeLocalDensityCriterion(const CriterionOptions& options);
std::unique_ptr<Criterion> makeGlobalDensityCriterion(const CriterionOptions& options);
std::unique_ptr<Criterion> makeVisibleSurfaceCriterion(const CriterionOptions& options);
std::unique_ptr<Criterion> makeVisibleSurfaceNeighboursCriterion(const CriterionOptions& options);
std::unique_ptr<Criterion> makeAutoCriterion(const CriterionOptions& options);

/// In the order of the Strategy values.
inline constexpr StrategySpec kStrategies[] = {
    {Strategy::Uniform, "Uniform", &makeCosineSampler, nullptr, false, false, "",
     "plain cosine-weighted sampling (the form-factor measure)"},
    {Strategy::LocalDensity, "LocalDensity", &makeHemisphereSampler, &makeLocalDensityCriterion,
     true, false, "2.2",
     "by the number of patches the probe rays of each spherical triangle cross"},
    {Strategy::GlobalDensity, "GlobalDensity", &makeHemisphereSampler, &makeGlobalDensityCriterion,
     true, false, "2.3",
     "by the number of patch centroids inside each spherical triangle's pyramid"},
    {Strategy::GlobalDensityDynamic, "GlobalDensityDynamic", &makeDynamicHemisphereSampler,
     &makeGlobalDensityCriterion, true, true, "2.4",
     "GlobalDensity steered by the distinct patches each region's rays reached"},
    {Strategy::VisibleSurface, "VisibleSurface", &makeHemisphereSampler,
     &makeVisibleSurfaceCriterion, false, false, "3.2",
     "split where a triangle's vertex probes see different surfaces; equal rays per leaf"},
    {Strategy::VisibleSurfaceNeighbours, "VisibleSurfaceNeighbours", &makeHemisphereSampler,
     &makeVisibleSurfaceNeighboursCriterion, false, false, "3.1",
     "split where a zone's surface differs from an edge neighbour's"},
    {Strategy::VisibleSurfaceDynamic, "VisibleSurfaceDynamic", &makeDynamicHemisphereSampler,
     &makeVisibleSurfaceCriterion, false, true, "conclusion",
     "VisibleSurface steered by the distinct patches each region's rays reached"},
    {Strategy::Auto, "Auto", &makeHemisphereSampler, &makeAutoCriterion, false, false, "",
     "a five-ray pilot per patch: subdivided (by importance) only where it can pay, otherwise "
     "cosine sampling"},
};

static_assert(detail::rowsInOrder(kStrategies), "kStrategies rows follow the Strategy values");

/// The names, by Strategy value.
inline constexpr auto kStrategyNames = detail::tableNames(kStrategies);

constexpr const StrategySpec& strategySpec(Strategy s) {
  return kStrategies[static_cast<size_t>(s)];
}
/// The strategy of this name (nullptr when none has it).
const StrategySpec* findStrategy(std::string_view name);
/// Throws std::invalid_argument naming the strategies for an unknown name.
Strategy strategyNamed(std::string_view name);

/// The sampler of a strategy: the one place a strategy becomes a sampler.
std::unique_ptr<Sampler> makeSampler(Strategy strategy, const CriterionOptions& criterion,
                                     const HemisphereOptions& hemisphere);

}  // namespace hemirad
