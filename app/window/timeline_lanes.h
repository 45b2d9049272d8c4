#pragma once
// The timeline's lanes for a sequence, all in master time: LiDAR frames, video and IMU
// frames placed by their clock models, 2D tracks (a bar per ID, the performer's marked),
// sync peaks (draggable), fit segments coloured by state, review items and bookmarks.

#include <QString>
#include <vector>

#include "core/model/detection.h"
#include "core/pipeline/stream_clocks.h"
#include "widgets/timeline/timeline_lane.h"

namespace s4d {
class ProjectStore;
}

namespace s4d::app {

struct PeakMark {
  QString stream;  // lidar | rgb | mocap (sync.peak key "<stream>/<index>")
  QString key;
  double masterTime = 0;
};

struct SegmentMark {
  QString id, label;
  int first = 0, last = 0;  // LiDAR frames
  QString state;            // "" (not fitted), "pending" (fitted), "accepted", "rejected", "failed"
};

struct ReviewMark {
  int frame = 0;
  QString problem, state;
};

// What the project adds to the lanes.
struct ProjectLaneData {
  std::vector<PeakMark> peaks;  // by stream, then time
  std::vector<SegmentMark> segments;
  std::vector<ReviewMark> reviewItems;
};
// Through the typed readers of sync.peak (sync::readStoredPeaks), fit.segment + fit.result
// (pipeline::readFitSummaries) and review.item (mapping::readReviewItems); unreadable entries
// are skipped.
ProjectLaneData readProjectLaneData(ProjectStore& store, const pipeline::StreamClocks& clocks);

struct LaneInputs {
  std::vector<double> lidarTimes;        // every LiDAR frame of the capture, gaps included
  std::vector<std::size_t> lidarGaps;    // frames without a PCD file (lidar_timeline.h)
  std::vector<double> videoStreamTimes;  // per video frame, seconds on the video clock
  int imuFrames = 0;
  double imuRate = 100.0;
  pipeline::StreamClocks clocks;
  const std::vector<std::vector<Detection>>* boxesByVideoFrame = nullptr;
  int performerTrack = -1;
  int maxTrackRows = 12;  // the longest tracks (and the performer's) get a bar
  ProjectLaneData project;
  std::vector<double> bookmarks;
};

// Lane ids: lidar, lidar.gaps (when there are any), video, imu, tracks, peaks.<stream>,
// segments, review, bookmarks (last).
std::vector<ui::TimelineLane> buildTimelineLanes(const LaneInputs& in);

}  // namespace s4d::app
