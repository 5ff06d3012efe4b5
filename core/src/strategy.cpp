#include "hemirad/strategy.h"

#include <stdexcept>
#include <string>

#include "hemirad/criteria.h"
#include "hemirad/hemisphere_sampler.h"
#include "hemirad/sampler.h"

namespace hemirad {

std::unique_ptr<Sampler> makeCosineSampler(const StrategySpec&, const CriterionOptions&,
                                           const HemisphereOptions&) {
  return std::make_unique<UniformSampler>();
}

std::unique_ptr<Sampler> makeHemisphereSampler(const StrategySpec& s, const CriterionOptions& c,
                                               const HemisphereOptions& h) {
  return std::make_unique<HemisphereSampler>(s.id, s.criterion(c), h);
}

std::unique_ptr<Sampler> makeDynamicHemisphereSampler(const StrategySpec& s,
                                                      const CriterionOptions& c,
                                                      const HemisphereOptions& h) {
  return std::make_unique<DynamicHemisphereSampler>(s.id, s.criterion(c), h);
}

const StrategySpec* findStrategy(std::string_view name) {
  for (const StrategySpec& s : kStrategies)
    if (name == s.name) return &s;
  return nullptr;
}

Strategy strategyNamed(std::string_view name) {
  if (const StrategySpec* s = findStrategy(name)) return s->id;
  std::string known;
  for (const StrategySpec& s : kStrategies)
    known += (known.empty() ? "" : ", ") + std::string(s.name);
  throw std::invalid_argument("unknown Strategy '" + std::string(name) + "'; one of " + known);
}

std::unique_ptr<Sampler> makeSampler(Strategy strategy, const CriterionOptions& criterion,
                                     const HemisphereOptions& hemisphere) {
  const auto index = static_cast<size_t>(strategy);
  if (index >= std::size(kStrategies))
    throw std::invalid_argument("Strategy " + std::to_string(index) + " does not exist; 0 to " +
                                std::to_string(std::size(kStrategies) - 1));
  const StrategySpec& spec = kStrategies[index];
  return spec.sampler(spec, criterion, hemisphere);
}

}  // namespace hemirad
