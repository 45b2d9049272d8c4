// Waveform timing against closed-form signals.
#include <gtest/gtest.h>

#include <cmath>

#include "core/sync/waveform_alignment.h"

namespace s4d::sync {
namespace {

// A jump-like bump: zero, then a parabola of height 0.3 over [-0.25, 0.25] s about t = 0.
double bump(double t) {
  return std::abs(t) < 0.25 ? 0.3 * (1 - 16 * t * t) : 0.0;
}

Waveform sampled(double rate, double from, double to, double shift, double a, double s) {
  Waveform w;
  for (double t = from; t <= to; t += 1 / rate) {
    w.times.push_back(t);
    w.values.push_back(a + s * bump(t - shift));
  }
  return w;
}

TEST(WaveformAlignment, RecoversASubFrameShiftWithScaleAndOffset) {
  const Waveform templ = sampled(100, -2, 2, 0, 0, 1);
  // A 20 Hz stream of the same bump, 13.7 ms late, in other units and on another floor.
  const Waveform stream = sampled(20, -1.5, 1.5, 0.0137, 1.2, 2.5);
  const WaveformAlignment a = alignToTemplate(templ, 0.0, stream, 0.05);
  ASSERT_TRUE(a.valid);
  EXPECT_NEAR(a.time, 0.0137, 0.001);
  EXPECT_NEAR(a.scale, 2.5, 0.05);
  EXPECT_LT(a.rms, 0.01);
}

TEST(WaveformAlignment, GapsAreSkippedAndTooFewSamplesAreRefused) {
  const Waveform templ = sampled(100, -2, 2, 0, 0, 1);
  Waveform stream = sampled(30, -1.5, 1.5, -0.021, 0, 1);
  for (std::size_t i = 40; i < 44; ++i) stream.values[i] = std::nan("");
  const WaveformAlignment a = alignToTemplate(templ, 0.0, stream, -0.05);
  ASSERT_TRUE(a.valid);
  EXPECT_NEAR(a.time, -0.021, 0.001);
  // A flat stream has no jump to time: no positive scale.
  Waveform flat = stream;
  for (double& v : flat.values) v = 0.5;
  EXPECT_FALSE(alignToTemplate(templ, 0.0, flat, 0.0).valid);
  Waveform sparse;
  sparse.times = {-0.1, 0.0, 0.1};
  sparse.values = {0.1, 0.3, 0.1};
  EXPECT_FALSE(alignToTemplate(templ, 0.0, sparse, 0.0).valid);
}

}  // namespace
}  // namespace s4d::sync
