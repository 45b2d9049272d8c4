#pragma once
// What the review panes need beyond the frames, read once per sequence on a worker: the
// overlay inputs, the default stream clocks, the IMU frame count and rate, and the plot
// curves (IMU foot heights, the performer's point count per LiDAR frame). Qt-free.

#include <memory>
#include <string>
#include <vector>

#include "core/base/job.h"
#include "core/overlay/overlay_sources.h"
#include "core/pipeline/stream_clocks.h"

namespace s4d {
class Sequence;
}

namespace s4d::pipeline {

struct TimeCurve {
  std::vector<double> times;  // master time
  std::vector<double> values;
};

struct SequenceExtras {
  std::shared_ptr<const overlay::OverlayInputs> overlay;
  StreamClocks defaultClocks;
  int imuFrames = 0;
  double imuRate = 100.0;
  TimeCurve leftFoot, rightFoot;  // metres, world z, from the labels' IMU motion
  // The same from the mocap npz at its own rate (100 Hz), on the IMU stream's clock (map
  // with the IMU clock model); empty without an npz.
  TimeCurve imuLeftFoot, imuRightFoot;
  TimeCurve performerPoints;          // points per LiDAR frame
  std::vector<std::string> problems;  // parts that could not be read, and why
};

// Never throws for a bad part: its problem is listed and the rest still loads.
SequenceExtras loadSequenceExtras(const Sequence& sequence, JobContext& job);

}  // namespace s4d::pipeline
