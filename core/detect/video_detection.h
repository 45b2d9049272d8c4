#pragma once
// Runs a PersonDetector over a video: every `stride` frames the detector sees the decoded
// frame, the frames in between get interpolated boxes (box_interpolation.h). Reports
// progress and checks cancel per keyframe, so it runs on a worker.

#include <vector>

#include "core/base/job.h"
#include "core/detect/box_interpolation.h"
#include "core/detect/person_detector.h"
#include "core/model/detection.h"

namespace s4d {
class VideoReader;
}

namespace s4d::detect {

struct VideoDetectionOptions {
  int stride = 5;           // detector runs on every stride-th frame (1 = every frame)
  int firstFrame = 0;       // first frame to cover
  int lastFrame = -1;       // last frame to cover (inclusive); -1 = the video's last frame
  bool interpolate = true;  // false: only keyframes get boxes
  BoxInterpolationOptions interpolation;
};

struct VideoDetectionResult {
  std::vector<Detection> detections;  // sorted by frame, trackId -1
  std::vector<int> keyframes;         // frames the detector ran on (the last frame included)
  int framesCovered = 0;              // lastFrame - firstFrame + 1
  double decodeSeconds = 0;           // wall time spent decoding frames
  double detectSeconds = 0;           // wall time spent in the detector
  // Keyframes per second of wall time (decode + detect), and covered frames per second.
  double keyframesPerSecond() const;
  double framesPerSecond() const;
};

// Throws InvalidArgument for stride < 1 or a frame range outside the video, FormatError
// (from the reader) for frames that cannot be decoded, Cancelled when the job is cancelled.
VideoDetectionResult detectPeopleInVideo(VideoReader& video, PersonDetector& detector,
                                         const VideoDetectionOptions& options = {},
                                         JobContext* job = nullptr);

}  // namespace s4d::detect
