#pragma once
// What a raw capture (LiDAR frames, trajectory, video, BVH: no labels, no dataset_params)
// still lacks before it can be annotated, and which step makes it: the studio lists these
// when it opens a sequence so the annotator knows what to run next. Names only; nothing
// is read.

#include <string>
#include <vector>

#include "core/sequence/sequence_layout.h"

namespace s4d {

enum class CaptureStep { BuildSceneMap, DetectPeople, ConvertBvh, WriteLabels };

struct CaptureHint {
  std::string missing;    // what is not there, e.g. "no scene map (lidar_data/*.ply|pcd)"
  std::string remedy;     // what to run, e.g. "Capture > Build scene map"
  bool runnable = false;  // its inputs exist (e.g. a BVH for Convert BVH to SMPL)
  CaptureStep step = CaptureStep::BuildSceneMap;
};

// One hint per missing part that a capture step can make, in pipeline order; empty for a
// sequence that has them all. The last is the labels skeleton (Capture > Write labels), which
// the sync, fit and export read; it needs the IMU motion and the LiDAR frames. A missing input (no
// frames, no video, no BVH) makes the hint not runnable and says so in `remedy`.
std::vector<CaptureHint> captureHints(const SequenceLayout& layout);

// True when the folder has neither labels nor dataset_params.json: a raw capture.
bool isRawCapture(const SequenceLayout& layout);

}  // namespace s4d
