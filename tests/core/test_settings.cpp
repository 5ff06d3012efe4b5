// The settings and strategy tables (settings.h, strategy.h): every default in
// its range, names unique, the engine's option structs default to the table,
// and the JSON export carries every row.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "hemirad/criteria.h"
#include "hemirad/hemisphere_sampler.h"
#include "hemirad/scene.h"
#include "hemirad/settings.h"
#include "hemirad/solver.h"

using namespace hemirad;

TEST(Settings, DefaultsAreInRangeAndNamesUnique) {
  std::set<std::string> names;
  for (size_t i = 0; i < std::size(kSettings); ++i) {
    const SettingSpec& s = kSettings[i];
    SCOPED_TRACE(s.name);
    EXPECT_TRUE(names.insert(s.name).second);
    EXPECT_TRUE(names.insert(s.keyword).second);
    EXPECT_GT(std::string(s.doc).size(), 10u);
    EXPECT_LE(s.minimum, s.maximum);
    if (s.kind != SettingKind::Text && s.kind != SettingKind::IdList)
      EXPECT_TRUE(inRange(static_cast<Setting>(i), s.defaultValue));
    if (s.kind == SettingKind::Choice) {
      EXPECT_GE(s.choices.count, 2u);
      EXPECT_EQ(s.maximum, s.choices.count - 1.0);
    }
    EXPECT_EQ(findSetting(s.name), &s);
    EXPECT_EQ(findSetting(s.keyword), &s);
  }
  EXPECT_EQ(findSetting("NoSuchSetting"), nullptr);
}

TEST(Settings, OptionStructsDefaultToTheTable) {
  const SolverOptions o;
  EXPECT_EQ(o.rays, 1000000u);
  EXPECT_EQ(o.batches, settingDefault<uint32_t>(Setting::Batches));
  EXPECT_EQ(o.convergenceThreshold, settingSpec(Setting::ConvergenceThreshold).defaultValue);
  EXPECT_EQ(o.maxIterations, settingDefault<uint32_t>(Setting::MaxIterations));
  const CriterionOptions c;
  EXPECT_EQ(c.maxLevel, 3);
  EXPECT_EQ(c.subdivision, Subdivision::Adaptive);
  const HemisphereOptions h;
  EXPECT_EQ(h.uniformFraction, 0.2);
  EXPECT_EQ(h.allocation, Allocation::Projected);
  EXPECT_EQ(settingDefault<Strategy>(Setting::Strategy), Strategy::Uniform);
  EXPECT_EQ(o.points, PointSetKind::Sobol);
  EXPECT_EQ(o.estimator, EstimatorKind::Bidirectional);
  EXPECT_TRUE(o.directLight);
  EXPECT_TRUE(o.controlVariate);
}

TEST(Settings, RangesClampAndName) {
  EXPECT_EQ(rangeError(Setting::Batches, 1), "Batches is 1; it must be a whole number in [2, 64]");
  EXPECT_EQ(rangeError(Setting::UniformFraction, 1.5),
            "UniformFraction is 1.5; it must be in [0, 1]");
  EXPECT_EQ(rangeError(Setting::MaxLevel, 2.5),
            "MaxLevel is 2.5; it must be a whole number in [0, 8]");
  EXPECT_EQ(rangeError(Setting::MaxLevel, 8), "");
  EXPECT_NE(rangeError(Setting::Exposure, std::nan("")), "");
  EXPECT_EQ(clampSetting(Setting::UniformFraction, -1.0), 0.0);
  EXPECT_EQ(clampSetting(Setting::Seed, int64_t{-5}), 0);
  EXPECT_EQ(clampSetting(Setting::Seed, INT64_MAX), INT64_MAX);
  EXPECT_EQ(clampSetting(Setting::Rays, INT64_MAX), int64_t{1} << 62);
  // Whole numbers exactly, beyond 2^53 (2^62 + 1 is 2^62 as a double).
  EXPECT_EQ(wholeRangeError(Setting::Rays, int64_t{1} << 62), "");
  EXPECT_EQ(wholeRangeError(Setting::Rays, (int64_t{1} << 62) + 1),
            "Rays is 4611686018427387905; it must be a whole number in [1, 2^62]");
  EXPECT_EQ(wholeRangeError(Setting::Rays, 0), "Rays is 0; it must be a whole number in [1, 2^62]");
  EXPECT_EQ(wholeRangeError(Setting::Seed, INT64_MAX), "");
  EXPECT_EQ(wholeRangeError(Setting::GlyphPatchIds, -1),
            "GlyphPatchIds is -1; it must be a whole number in [0, 2^63-1]");
  SolverOptions o;
  o.batches = 1;
  EXPECT_THROW(
      {
        try {
          UniformSampler u;
          solve(Scene(SceneDescription{}), u, o);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("Batches is 1"), std::string::npos);
          throw;
        }
      },
      std::invalid_argument);
}

TEST(Strategies, TableNamesFactoriesAndErrors) {
  for (const StrategySpec& s : kStrategies) {
    SCOPED_TRACE(s.name);
    EXPECT_EQ(findStrategy(s.name), &s);
    EXPECT_EQ(strategyNamed(s.name), s.id);
    EXPECT_STREQ(kStrategyNames[static_cast<size_t>(s.id)], s.name);
    const auto sampler = makeSampler(s.id, CriterionOptions{}, HemisphereOptions{});
    ASSERT_TRUE(sampler);
    EXPECT_EQ(sampler->strategy(), s.id);
    EXPECT_EQ(dynamic_cast<HemisphereSampler*>(sampler.get()) != nullptr, s.criterion != nullptr);
    EXPECT_EQ(sampler->observes(), s.observes);
    EXPECT_EQ(s.observes, s.sampler == &makeDynamicHemisphereSampler);
    if (s.readsSubdivision) EXPECT_NE(s.criterion, nullptr);
  }
  try {
    strategyNamed("Bogus");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'Bogus'; one of Uniform, LocalDensity"),
              std::string::npos);
  }
  EXPECT_THROW(makeSampler(static_cast<Strategy>(200), {}, {}), std::invalid_argument);
}

TEST(Settings, JsonCarriesEveryRow) {
  const std::string j = settingsTableJson();
  for (const SettingSpec& s : kSettings)
    EXPECT_NE(j.find("\"name\": \"" + std::string(s.name) + "\""), std::string::npos) << s.name;
  for (const StrategySpec& s : kStrategies)
    EXPECT_NE(j.find("\"name\": \"" + std::string(s.name) + "\", \"value\""), std::string::npos);
  EXPECT_NE(j.find("\"maximum\": 9223372036854775807"), std::string::npos);
  EXPECT_NE(j.find("\"maximum\": 4611686018427387904"), std::string::npos);
  EXPECT_NE(j.find("\"default\": 1000000"), std::string::npos);
}
