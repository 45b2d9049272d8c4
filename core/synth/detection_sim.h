#pragma once
// What a person detector plus tracker reports on the synthetic video: the performer's box
// and COCO-17 keypoints with noise, missed frames, false positives, passers-by (walking
// boxes) and identity switches. The truth behind every detection is kept for ground_truth/.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/model/detection.h"
#include "core/synth/random.h"

namespace s4d::synth {

struct DetectionNoise {
  double boxNoise = 0.02;
  double keypointNoise = 3.0;  // pixels at 1080 rows
  double missRate = 0.05;
  double falsePositiveRate = 0.05;
  int imageWidth = 1920, imageHeight = 1080;
};

// The truth of one person in one video frame (already projected).
struct PersonView {
  bool visible = false;
  Box2d box;  // bounds of the projected body, clipped to the image
  bool hasKeypoints = false;
  CocoSkeleton keypoints{};  // x, y; confidence 2 visible, 0 outside the image
};

struct SimulatedDetection {
  Detection detection;
  std::string truth;  // "performer", "passerby_K" or "false_positive"
};

// Keeps tracker state across frames; call frame() for frames 0, 1, 2, ... in order.
class DetectionSimulator {
 public:
  DetectionSimulator(const DetectionNoise& noise, std::uint64_t seed);
  // people[0] is the performer, the others are passers-by.
  std::vector<SimulatedDetection> frame(int index, const std::vector<PersonView>& people);

 private:
  DetectionNoise noise_;
  std::uint64_t seed_;
  std::vector<int> trackIds_;   // current tracker id per person
  std::vector<int> missedRun_;  // consecutive missed frames per person
  int nextId_ = 1;
};

// Box of the passer-by K (a 0.5 x 0.5 x 1.7 m walker) at a capture time, in world coordinates:
// centre and half sizes of an axis-aligned box.
void passerByBox(int k, double t, std::uint64_t seed, Eigen::Vector3d& center,
                 Eigen::Vector3d& halfExtent);

}  // namespace s4d::synth
