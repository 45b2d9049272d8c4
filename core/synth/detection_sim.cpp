#include "core/synth/detection_sim.h"

#include <algorithm>
#include <cmath>

namespace s4d::synth {
namespace {
constexpr int kSwitchAfterMisses = 3;  // a track lost this long comes back with a new id
constexpr double kSwitchRate = 0.004;  // spontaneous identity switches per person-frame

Box2d clipBox(Box2d b, int w, int h) {
  b.x1 = std::clamp(b.x1, 0.0, w - 1.0);
  b.x2 = std::clamp(b.x2, 0.0, w - 1.0);
  b.y1 = std::clamp(b.y1, 0.0, h - 1.0);
  b.y2 = std::clamp(b.y2, 0.0, h - 1.0);
  return b;
}
}  // namespace

DetectionSimulator::DetectionSimulator(const DetectionNoise& noise, std::uint64_t seed)
    : noise_(noise), seed_(seed) {}

std::vector<SimulatedDetection> DetectionSimulator::frame(int index,
                                                          const std::vector<PersonView>& people) {
  Rng rng(seed_, kRngDetections, static_cast<std::uint64_t>(index));
  if (trackIds_.size() < people.size()) {
    trackIds_.resize(people.size(), -1);
    missedRun_.resize(people.size(), 0);
  }
  std::vector<SimulatedDetection> out;
  const double kpSigma = noise_.keypointNoise * noise_.imageHeight / 1080.0;
  for (std::size_t p = 0; p < people.size(); ++p) {
    const PersonView& v = people[p];
    const double boxArea = v.box.area();
    const bool tooSmall = boxArea < 16.0;
    if (!v.visible || tooSmall || rng.chance(noise_.missRate)) {
      ++missedRun_[p];
      continue;
    }
    if (trackIds_[p] < 0 || missedRun_[p] >= kSwitchAfterMisses || rng.chance(kSwitchRate))
      trackIds_[p] = nextId_++;
    missedRun_[p] = 0;
    SimulatedDetection d;
    d.truth = p == 0 ? "performer" : "passerby_" + std::to_string(p);
    Detection& det = d.detection;
    det.frame = index;
    det.trackId = trackIds_[p];
    const double w = v.box.width(), h = v.box.height();
    det.box.x1 = v.box.x1 + rng.normal(noise_.boxNoise * w);
    det.box.x2 = v.box.x2 + rng.normal(noise_.boxNoise * w);
    det.box.y1 = v.box.y1 + rng.normal(noise_.boxNoise * h);
    det.box.y2 = v.box.y2 + rng.normal(noise_.boxNoise * h);
    if (det.box.x2 < det.box.x1) std::swap(det.box.x1, det.box.x2);
    if (det.box.y2 < det.box.y1) std::swap(det.box.y1, det.box.y2);
    det.box = clipBox(det.box, noise_.imageWidth, noise_.imageHeight);
    det.score = std::clamp(0.75 + rng.normal(0.08), 0.3, 0.99);
    if (v.hasKeypoints) {
      det.hasKeypoints = true;
      for (int j = 0; j < kCocoJointCount; ++j) {
        const Keypoint2d& t = v.keypoints[j];
        Keypoint2d& k = det.keypoints[j];
        k.x = t.x + rng.normal(kpSigma);
        k.y = t.y + rng.normal(kpSigma);
        k.confidence = t.confidence > 0 ? std::clamp(0.8 + rng.normal(0.1), 0.05, 1.0)
                                        : std::clamp(0.1 + rng.normal(0.05), 0.0, 0.3);
      }
    }
    out.push_back(std::move(d));
  }
  // False positives: short-lived boxes somewhere in the image.
  double expected = noise_.falsePositiveRate;
  while (expected > 0 && rng.chance(std::min(1.0, expected))) {
    expected -= 1.0;
    SimulatedDetection d;
    d.truth = "false_positive";
    const double W = noise_.imageWidth, H = noise_.imageHeight;
    const double bw = rng.uniform(0.03, 0.15) * W, bh = bw * rng.uniform(1.2, 3.0);
    const double x = rng.uniform(0, W - bw), y = rng.uniform(0, std::max(1.0, H - bh));
    d.detection.frame = index;
    d.detection.trackId = nextId_++;
    d.detection.box = clipBox({x, y, x + bw, y + bh}, noise_.imageWidth, noise_.imageHeight);
    d.detection.score = rng.uniform(0.3, 0.6);
    out.push_back(std::move(d));
  }
  return out;
}

void passerByBox(int k, double t, std::uint64_t seed, Eigen::Vector3d& center,
                 Eigen::Vector3d& halfExtent) {
  Rng rng(seed, kRngPassersBy, static_cast<std::uint64_t>(k));
  // A straight walk back and forth across the open area in front of the back wall.
  const Eigen::Vector2d a(rng.uniform(-4, 6), rng.uniform(9.8, 12.0));
  const Eigen::Vector2d b(rng.uniform(14, 22), rng.uniform(-6, -3));
  const double speed = rng.uniform(0.9, 1.4), length = (b - a).norm();
  const double phase = std::fmod(rng.uniform(0, 2 * length) + speed * t, 2 * length);
  const double s = phase < length ? phase : 2 * length - phase;
  const Eigen::Vector2d xy = a + (b - a) * (s / length);
  center = Eigen::Vector3d(xy.x(), xy.y(), 0.85);
  halfExtent = Eigen::Vector3d(0.25, 0.25, 0.85);
}

}  // namespace s4d::synth
