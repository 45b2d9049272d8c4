#pragma once
// An MP4 of the sequence's video with overlays, drawn on the CPU with OpenCV (no display).
// Each video frame shows what the studio's video pane shows for it (core/pipeline
// video_overlay.h, core/overlay): the LiDAR frame at its master time (the sequence's clocks),
// projected through the calibrated camera with its lens distortion and coloured by depth, the
// current motion's SMPL mesh as a wireframe, tracked boxes with their IDs and COCO-17
// skeletons of that video frame.

#include <filesystem>
#include <memory>
#include <string>

#include "core/base/job.h"
#include "core/body/body_model.h"
#include "core/export/export_inputs.h"
#include "core/overlay/overlay_primitives.h"

namespace s4d {

struct OverlayVideoOptions {
  int maxFrames = -1;   // frames from the start to write; -1 = the whole video
  int pointStride = 1;  // draw every n-th LiDAR point (1 = all, as the video pane)
  bool drawBoxes = true, drawSkeletons = true, drawPoints = true, drawMesh = true;
  int crf = 23;
  std::string preset = "veryfast";
};

struct OverlayVideoSummary {
  int frames = 0;
  std::string encoder;
  int framesWithLidar = 0;  // video frames that had a LiDAR frame at their time
};

// The overlay of video frame `videoFrame` as the export draws it (the studio's, with the
// export's layers and the current motion); `lidarFrame` -1 when none is at its time.
class OverlayVideoFrames {
 public:
  OverlayVideoFrames(const ExportInputs& in, const BodyModel& model,
                     const OverlayVideoOptions& options);
  ~OverlayVideoFrames();
  overlay::FrameOverlay frame(int videoFrame, int lidarFrame) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Throws FormatError naming the video when the sequence has none or it cannot be decoded,
// InvalidArgument for bad options, Cancelled on cancel (no file is left behind).
OverlayVideoSummary exportOverlayVideo(const ExportInputs& in, const BodyModel& model,
                                       const std::filesystem::path& path,
                                       const OverlayVideoOptions& options, JobContext& job);

}  // namespace s4d
