// The true body stands on the scene: on the stairs and the platform as on the ground
// (a regression: the support search once started inside the stair blocks, so the body
// walked through the stairs at ground level).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/body/procedural_body.h"
#include "core/synth/performer_body.h"
#include "core/synth/performer_script.h"
#include "core/synth/scene.h"

namespace s4d::synth {
namespace {

TEST(SynthContact, FeetRestOnTheStairsAndThePlatform) {
  const BodyModel model = makeProceduralBodyModel();
  const PerformerScript script = PerformerScript::build(40.0);
  const Scene scene = buildDefaultScene();
  const PerformerBody body(model, {}, script, scene, 2);
  int checkedOnStairs = 0, samples = 0, touching = 0;
  double highestSupport = 0;
  for (const MotionSegment& seg : script.segments()) {
    if (seg.activity == Activity::Jump) continue;
    for (double t = seg.t0 + 0.05; t < seg.t1; t += 0.25) {
      const BodyFrame f = body.evaluate(t);
      // The lowest foot vertex touches the surface under it: no penetration, no floating.
      double gap = std::numeric_limits<double>::infinity(), support = 0;
      for (const int v : body.footVertices()) {
        const Eigen::Vector3d p = f.vertices.row(v).transpose();
        const double h = scene.heightAt(p.x(), p.y());
        if (p.z() - h < gap) {
          gap = p.z() - h;
          support = h;
        }
      }
      // The height is solved on a 100 Hz grid: where a foot crosses a stair edge between
      // grid points the higher support holds, so the body may float by up to one riser for
      // an instant, but never sinks into a step.
      EXPECT_GT(gap, -0.02) << "t = " << t;
      EXPECT_LT(gap, 0.25) << "t = " << t;
      ++samples;
      if (std::abs(gap) < 0.02) ++touching;
      highestSupport = std::max(highestSupport, support);
      if (seg.activity == Activity::Stairs) ++checkedOnStairs;
    }
  }
  EXPECT_GT(touching, 0.95 * samples);
  EXPECT_GT(checkedOnStairs, 3);
  EXPECT_GT(highestSupport, 1.0);  // the performer reached the 1.2 m platform
}

}  // namespace
}  // namespace s4d::synth
