#include "core/pipeline/video_overlay.h"
#include "core/sequence/lidar_timeline.h"

#include <algorithm>
#include <cmath>

#include "core/labels/dataset_params.h"
#include "core/sequence/sequence.h"
#include "core/sequence/sequence_layout.h"
#include "core/track/project_tracks.h"
#include "core/video/video_index.h"

namespace s4d::pipeline {

overlay::OverlayFiles overlayFilesOf(const SequenceLayout& l) {
  overlay::OverlayFiles f;
  f.labels = l.labels;
  f.datasetParams = l.datasetParams;
  f.detectionsMot = l.detectionsMot;
  f.detectionsCoco = l.detectionsCoco;
  return f;
}

StreamClocks sequenceStreamClocks(const Sequence& sequence, ProjectStore* store) {
  const auto& layout = sequence.layout();
  std::optional<labels::DatasetParams> params;
  if (!layout.datasetParams.empty()) params = labels::readDatasetParams(layout.datasetParams);
  const auto& times = sequence.lidarTimes();
  StreamClocks clocks =
      defaultStreamClocks(params ? &*params : nullptr, times.empty() ? 0.0 : times.front());
  if (store) applyProjectClocks(*store, clocks);
  return clocks;
}

int videoFrameAtMasterTime(const VideoIndex& index, const sync::PiecewiseClock& videoClock,
                           double masterTime) {
  return index.frameIndexAt(videoClock.toStream(masterTime));
}

int lidarFrameAtMasterTime(const std::vector<double>& times, double t, double tolerance) {
  return nearestTimeWithin(times, t, tolerance);
}

double lidarPairingTolerance(const std::vector<double>& lidarTimes) {
  return 0.5 * medianFramePeriod(lidarTimes) + 1e-6;
}

int lidarFrameOfVideoFrame(const VideoIndex& index, const sync::PiecewiseClock& videoClock,
                           const std::vector<double>& lidarTimes, int videoFrame,
                           double tolerance) {
  if (videoFrame < 0 || videoFrame >= static_cast<int>(index.frames.size())) return -1;
  return lidarFrameAtMasterTime(lidarTimes, videoClock.toMaster(index.seconds(videoFrame)),
                                tolerance);
}

std::shared_ptr<const overlay::TrackBoxes> overlayTrackBoxes(const std::vector<Detection>& tracks,
                                                             std::optional<int> performerTrack) {
  if (tracks.empty()) return nullptr;
  auto boxes = std::make_shared<overlay::TrackBoxes>();
  boxes->byVideoFrame = track::boxesByFrame(tracks);
  boxes->performerTrack = performerTrack.value_or(-1);
  return boxes;
}

}  // namespace s4d::pipeline
