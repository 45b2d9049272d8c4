// The overlay export draws what the studio's video pane draws, in the right place: on a
// generated capture with no project, each video frame's SMPL mesh and skeletons sit on the
// performer of ground_truth/video_truth.npz, the frames are paired as the studio pairs them
// and give the same overlay, and the exported MP4 changes pixels where the performer is.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/base/job.h"
#include "core/export/export_inputs.h"
#include "core/export/export_sequence.h"
#include "core/export/overlay_video_export.h"
#include "core/npz/npz.h"
#include "core/pipeline/sequence_extras.h"
#include "core/pipeline/video_overlay.h"
#include "core/sequence/sequence.h"
#include "core/video/video_reader.h"
#include "generated_sequence.h"
#include "test_support.h"

namespace s4d {
namespace {

struct TruthFrames {
  std::vector<double> boxes;      // (M, 4), NaN when not visible
  std::vector<double> keypoints;  // (M, 17, 3)
  std::size_t count = 0;
  bool visible(std::size_t j) const { return std::isfinite(boxes[4 * j]); }
  Eigen::Vector2d centre(std::size_t j) const {
    return {0.5 * (boxes[4 * j] + boxes[4 * j + 2]), 0.5 * (boxes[4 * j + 1] + boxes[4 * j + 3])};
  }
  double height(std::size_t j) const { return boxes[4 * j + 3] - boxes[4 * j + 1]; }
};

TruthFrames readTruth(const std::filesystem::path& seq) {
  const NpzReader npz(seq / "ground_truth" / "video_truth.npz");
  TruthFrames t;
  t.boxes = npz.read("boxes").toDoubles();
  t.keypoints = npz.read("keypoints").toDoubles();
  t.count = t.boxes.size() / 4;
  return t;
}

// Centre of the drawn segments' bounding box; nullopt when none.
std::optional<Eigen::Vector2d> segmentsCentre(const std::vector<overlay::Segment2d>& s) {
  if (s.empty()) return std::nullopt;
  Eigen::Vector2f lo = s[0].a, hi = s[0].a;
  for (const auto& e : s) {
    lo = lo.cwiseMin(e.a).cwiseMin(e.b);
    hi = hi.cwiseMax(e.a).cwiseMax(e.b);
  }
  return (0.5f * (lo + hi)).cast<double>();
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

TEST(OverlayVideo, MeshAndSkeletonsSitOnTheTruePerformer) {
  // The walking capture: the performer moves across the picture, so a video frame paired
  // with the wrong LiDAR frame shows the body away from the performer.
  const auto& seq = test::walkingSequence();
  const ExportInputs in = loadExportInputs(seq);
  OverlayVideoOptions o;
  o.drawPoints = false;
  const OverlayVideoFrames frames(in, test::proceduralModel(), o);
  const VideoReader video(in.sequence->layout().video);
  const TruthFrames truth = readTruth(seq);
  ASSERT_EQ(truth.count, std::size_t(video.frameCount()));
  std::vector<double> meshOff, skeletonOff;
  for (int j = 0; j < video.frameCount(); j += 3) {
    if (!truth.visible(std::size_t(j)) || truth.height(std::size_t(j)) < 20) continue;
    const int lidar = pipeline::lidarFrameOfVideoFrame(video.index(), in.clocks.video.model,
                                                       in.sequence->lidarTimes(), j,
                                                       pipeline::lidarPairingTolerance(in.sequence->lidarTimes()));
    if (lidar < 0) continue;
    const overlay::FrameOverlay f = frames.frame(j, lidar);
    const double h = truth.height(std::size_t(j));
    if (const auto c = segmentsCentre(f.meshEdges))
      meshOff.push_back((*c - truth.centre(std::size_t(j))).norm() / h);
    // The detector's skeleton nearest the truth keypoints' centroid.
    Eigen::Vector2d kc = Eigen::Vector2d::Zero();
    int n = 0;
    for (int k = 0; k < 17; ++k) {
      const double* p = &truth.keypoints[(std::size_t(j) * 17 + std::size_t(k)) * 3];
      if (p[2] > 0 && std::isfinite(p[0])) kc += Eigen::Vector2d(p[0], p[1]), ++n;
    }
    if (n == 0 || f.keypoints.empty()) continue;
    kc /= n;
    double best = std::numeric_limits<double>::infinity();
    for (const auto& k : f.keypoints)
      best = std::min(best, (k.pixel.cast<double>() - kc).norm() / h);
    skeletonOff.push_back(best);
  }
  std::printf("mesh centre off by a median %.3f box heights (max %.3f), skeleton %.3f\n",
              median(meshOff), *std::max_element(meshOff.begin(), meshOff.end()),
              median(skeletonOff));
  ASSERT_GT(meshOff.size(), 20u);
  ASSERT_GT(skeletonOff.size(), 20u);
  // The IMU motion drifts a little; a video frame paired with the wrong LiDAR frame put the
  // body a median 0.37 box heights off.
  EXPECT_LT(median(meshOff), 0.08);
  EXPECT_LT(*std::max_element(meshOff.begin(), meshOff.end()), 0.2);
  EXPECT_LT(median(skeletonOff), 0.5);  // some keypoint of the skeleton within half a box
}

TEST(OverlayVideo, PairsFramesAndDrawsAsTheStudiosVideoPane) {
  const auto& seq = test::generatedSequence();
  const ExportInputs in = loadExportInputs(seq);
  OverlayVideoOptions o;
  o.drawPoints = false;
  const OverlayVideoFrames frames(in, test::proceduralModel(), o);
  // The studio: the review panes' inputs (sequence_extras) and the playhead's LiDAR frame.
  NullJobContext job;
  const pipeline::SequenceExtras extras = pipeline::loadSequenceExtras(*in.sequence, job);
  ASSERT_TRUE(extras.overlay);
  const VideoReader video(in.sequence->layout().video);
  const auto& times = in.sequence->lidarTimes();
  int compared = 0;
  for (std::size_t f = 0; f < times.size(); f += 7) {
    const int v =
        pipeline::videoFrameAtMasterTime(video.index(), extras.defaultClocks.video.model, times[f]);
    ASSERT_GE(v, 0);
    // Before the video starts (or after it ends) the pane holds its first (last) frame.
    const double shown = extras.defaultClocks.video.model.toMaster(video.index().seconds(v));
    if (std::abs(shown - times[f]) > 0.5 / video.info().fps) continue;
    EXPECT_EQ(pipeline::lidarFrameOfVideoFrame(video.index(), in.clocks.video.model, times, v,
                                               pipeline::lidarPairingTolerance(times)),
              int(f))
        << "video frame " << v;
    overlay::OverlayRequest r;
    r.videoFrame = v;
    r.lidarFrame = int(f);
    r.layers.mesh = true;
    const overlay::FrameOverlay pane = overlay::buildFrameOverlay(*extras.overlay, r);
    const overlay::FrameOverlay exported = frames.frame(v, int(f));
    ASSERT_EQ(pane.meshEdges.size(), exported.meshEdges.size()) << "LiDAR frame " << f;
    for (std::size_t e = 0; e < pane.meshEdges.size(); e += 97) {
      EXPECT_LT((pane.meshEdges[e].a - exported.meshEdges[e].a).norm(), 1e-3f);
      EXPECT_LT((pane.meshEdges[e].b - exported.meshEdges[e].b).norm(), 1e-3f);
    }
    EXPECT_EQ(pane.boxes.size(), exported.boxes.size());
    EXPECT_EQ(pane.keypoints.size(), exported.keypoints.size());
    compared += pane.meshEdges.empty() ? 0 : 1;
  }
  EXPECT_GT(compared, 10);
}

TEST(OverlayVideo, TheExportedVideoChangesPixelsWhereThePerformerIs) {
  test::TempDir dir("exoverlay");
  const auto& seq = test::walkingSequence();
  ExportOptions o;
  o.video.maxFrames = 300;
  o.video.drawPoints = false;
  o.video.drawBoxes = false;
  NullJobContext job;
  const ExportResult r = exportSequence(seq, dir / "out", ExportParts::parse("video"), o, job);
  ASSERT_EQ(r.files.size(), 1u);
  VideoReader out(r.files[0]);
  VideoReader src(seq / "rgb_data" / "seq001_synth.MP4");
  const TruthFrames truth = readTruth(seq);
  int checked = 0;
  for (int j = 10; j < 300; j += 40) {
    if (!truth.visible(std::size_t(j))) continue;
    const ImageRgb8 a = src.frame(j), b = out.frame(j);
    const double* box = &truth.boxes[4 * std::size_t(j)];
    const double margin = 0.25 * truth.height(std::size_t(j));
    std::size_t inside = 0, outside = 0;
    for (int y = 0; y < b.height; ++y)
      for (int x = 0; x < b.width; ++x) {
        int d = 0;
        for (int c = 0; c < 3; ++c)
          d += std::abs(int(a.row(y)[3 * x + c]) - int(b.row(y)[3 * x + c]));
        if (d < 120) continue;
        const bool in = x >= box[0] - margin && x <= box[2] + margin && y >= box[1] - margin &&
                        y <= box[3] + margin;
        ++(in ? inside : outside);
      }
    std::printf("frame %d: %zu changed pixels near the performer, %zu elsewhere\n", j, inside,
                outside);
    EXPECT_GT(inside, 30u) << "frame " << j;
    EXPECT_GT(inside, 4 * outside) << "frame " << j << ": " << outside << " changed outside";
    ++checked;
  }
  EXPECT_GE(checked, 2);
}

}  // namespace
}  // namespace s4d
