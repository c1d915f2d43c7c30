// cheapestLevels (bench/accuracy/level_oracle.h), the bound the anti-aliasing benchmark sets
// beside adaptive sampling, on choices small enough to work out by hand.
#include <gtest/gtest.h>

#include "level_oracle.h"

namespace sandray::accuracy {
namespace {

LevelCosts level(std::vector<double> seconds, std::vector<double> squaredError) {
  return LevelCosts{std::move(squaredError), std::move(seconds)};
}

TEST(LevelOracle, RefinesOnlyThePixelsTheTargetNeeds) {
  // Three pixels: flat, a bad edge and a mild one. The fine level is exact and four times dearer.
  std::vector<LevelCosts> levels{level({1, 1, 1}, {0, 4, 1}), level({4, 4, 4}, {0, 0, 0})};
  LevelChoice c = cheapestLevels(levels, 0, 1.0);
  ASSERT_TRUE(c.reached);
  EXPECT_DOUBLE_EQ(c.seconds, 6);  // only the bad edge refined
  EXPECT_DOUBLE_EQ(c.squaredError, 1);
  EXPECT_NEAR(c.shareAtLevel[0], 2.0 / 3, 1e-12);
  EXPECT_NEAR(c.shareAtLevel[1], 1.0 / 3, 1e-12);
  // A tighter target refines the mild edge too.
  c = cheapestLevels(levels, 0, 0.5);
  ASSERT_TRUE(c.reached);
  EXPECT_DOUBLE_EQ(c.seconds, 9);
  EXPECT_DOUBLE_EQ(c.squaredError, 0);
}

TEST(LevelOracle, ACoarseLevelsLuckIsNotCredited) {
  // The coarse level happened to land on the reference where the fine one is 0.5 off.
  std::vector<LevelCosts> levels{level({1}, {0}), level({4}, {0.5})};
  LevelChoice c = cheapestLevels(levels, 0, 0.5);
  ASSERT_TRUE(c.reached);
  EXPECT_DOUBLE_EQ(c.seconds, 1);
  EXPECT_DOUBLE_EQ(c.squaredError, 0.5);  // credited with the fine level's error, not 0
  EXPECT_FALSE(cheapestLevels(levels, 0, 0.25).reached);
}

TEST(LevelOracle, StartsAtTheFirstLevelItIsGiven) {
  std::vector<LevelCosts> levels{level({1, 1}, {0, 0}), level({4, 4}, {0, 1}), level({16, 16}, {0, 0})};
  LevelChoice c = cheapestLevels(levels, 1, 0.0);
  ASSERT_TRUE(c.reached);
  EXPECT_DOUBLE_EQ(c.seconds, 4 + 16);
  EXPECT_DOUBLE_EQ(c.shareAtLevel[0], 0);
  EXPECT_FALSE(cheapestLevels(levels, 3, 0.0).reached);  // no such level
}

}  // namespace
}  // namespace sandray::accuracy
