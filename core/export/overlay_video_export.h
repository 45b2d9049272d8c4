#pragma once
// An MP4 of the sequence's video with overlays, drawn on the CPU with OpenCV (no display):
//   boxes with their track IDs, COCO-17 skeletons (labels' skel_2d), the LiDAR frame nearest
//   in time projected and coloured by depth, and the current motion's SMPL mesh as a
//   wireframe, projected through the calibrated camera with its lens distortion.
// Video frame j is placed on the LiDAR clock by RGB_frames lidar_tstamps[j]; without
// RGB_frames only the boxes are drawn.

#include <filesystem>

#include "core/base/job.h"
#include "core/body/body_model.h"
#include "core/export/export_inputs.h"

namespace s4d {

struct OverlayVideoOptions {
  int maxFrames = -1;      // frames from the start to write; -1 = the whole video
  int pointStride = 1;     // draw every n-th LiDAR point (1 = all)
  double maxDepth = 30.0;  // metres mapped to the far end of the depth colours
  bool drawBoxes = true, drawSkeletons = true, drawPoints = true, drawMesh = true;
  int crf = 23;
  std::string preset = "veryfast";
};

struct OverlayVideoSummary {
  int frames = 0;
  std::string encoder;
};

// Throws FormatError naming the video when the sequence has none or it cannot be decoded,
// InvalidArgument for bad options, Cancelled on cancel (no file is left behind).
OverlayVideoSummary exportOverlayVideo(const ExportInputs& in, const BodyModel& model,
                                       const std::filesystem::path& path,
                                       const OverlayVideoOptions& options, JobContext& job);

}  // namespace s4d
