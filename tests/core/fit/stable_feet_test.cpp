#include "core/fit/stable_feet.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/base/error.h"

namespace s4d::fit {
namespace {

// n frames at 20 Hz; every sole set at x(i) (metres), 2 cm above the floor.
SoleTrack track(int n, double (*x)(int)) {
  SoleTrack t;
  for (int i = 0; i < n; ++i) {
    t.times.push_back(0.05 * i);
    std::array<Eigen::Vector3d, 4> c;
    c.fill(Eigen::Vector3d(x(i), 0, 0.02));
    t.centres.push_back(c);
    t.heights.push_back({0.02, 0.02, 0.02, 0.02});
  }
  return t;
}

int countPlanted(const std::vector<std::array<bool, 4>>& flags, int set = 0) {
  int n = 0;
  for (const auto& f : flags) n += f[set];
  return n;
}

// A planted sole jittering +-8 mm frame to frame (0.32 m/s per step, the IMU's joint noise):
// the frame-to-frame test marks none, a 4-frame window (net displacement 0) marks every one.
TEST(PlantedSoles, WindowSeesThroughFrameToFrameJitter) {
  const SoleTrack t = track(20, [](int i) { return i % 2 ? 0.008 : -0.008; });
  StableFootRule rule;
  EXPECT_EQ(countPlanted(plantedSoles(t, 0, 19, rule)), 0);
  rule.window = 4;
  EXPECT_EQ(countPlanted(plantedSoles(t, 0, 19, rule)), 20);
}

// A walking foot (1 m/s) is never planted, whatever the window.
TEST(PlantedSoles, MovingSoleIsNeverPlanted) {
  const SoleTrack t = track(20, [](int i) { return 0.05 * i; });
  for (const int w : {1, 2, 4, 8}) {
    StableFootRule rule;
    rule.window = w;
    EXPECT_EQ(countPlanted(plantedSoles(t, 0, 19, rule)), 0) << "window " << w;
  }
}

// A sole that lands at frame 10 (1 m/s before, still after): with a window, one slow side
// suffices, so the landing frame is planted and no swing frame is.
TEST(PlantedSoles, LandingFrameIsPlantedWithAWindow) {
  const SoleTrack t = track(20, [](int i) { return i < 10 ? 0.05 * i : 0.5; });
  StableFootRule rule;
  rule.window = 3;
  const auto flags = plantedSoles(t, 0, 19, rule);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(flags[i][2], i >= 10) << "frame " << i;
  // Frame to frame, the landing frame's step in is fast: stance starts one frame later.
  const auto strict = plantedSoles(t, 0, 19, StableFootRule{});
  EXPECT_FALSE(strict[10][0]);
  EXPECT_TRUE(strict[11][0]);
}

// A still sole 20 cm above the floor is not planted under a 5 cm height test; an unknown
// height (no floor there) passes; a sub-range keeps its neighbours.
TEST(PlantedSoles, HeightTestRejectsSolesAboveTheFloor) {
  SoleTrack t = track(10, [](int) { return 0.0; });
  for (auto& h : t.heights) h = {0.2, std::nan(""), 0.04, 0.06};
  StableFootRule rule;
  rule.window = 2;
  rule.maxHeight = 0.05;
  const auto flags = plantedSoles(t, 3, 6, rule);
  ASSERT_EQ(flags.size(), 4u);
  for (const auto& f : flags) {
    EXPECT_FALSE(f[0]);
    EXPECT_TRUE(f[1]);
    EXPECT_TRUE(f[2]);
    EXPECT_FALSE(f[3]);
  }
  rule.maxHeight = 0;  // off
  EXPECT_EQ(countPlanted(plantedSoles(t, 0, 9, rule), 0), 10);
}

TEST(PlantedSoles, BadInputThrows) {
  SoleTrack t = track(5, [](int) { return 0.0; });
  EXPECT_THROW(plantedSoles(t, 0, 5, {}), InvalidArgument);
  EXPECT_THROW(plantedSoles(t, 3, 2, {}), InvalidArgument);
  StableFootRule rule;
  rule.window = 0;
  EXPECT_THROW(plantedSoles(t, 0, 4, rule), InvalidArgument);
  t.heights.pop_back();
  EXPECT_THROW(plantedSoles(t, 0, 4, {}), InvalidArgument);
  // Times that do not increase make a speed infinite: nothing planted, no crash.
  SoleTrack still = track(5, [](int) { return 0.0; });
  for (auto& time : still.times) time = 0;
  EXPECT_EQ(countPlanted(plantedSoles(still, 0, 4, {})), 0);
}

}  // namespace
}  // namespace s4d::fit
