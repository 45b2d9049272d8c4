#pragma once
// How a video frame and a LiDAR frame are shown together, for both faces: the studio's video
// pane and the overlay export pair frames and build their overlays here, through one clock
// model (stream_clocks.h) and one projection (core/overlay), so the two always draw the same
// body in the same place. Qt-free.

#include <memory>
#include <optional>
#include <vector>

#include "core/model/detection.h"
#include "core/overlay/overlay_sources.h"
#include "core/pipeline/stream_clocks.h"

namespace s4d {
class ProjectStore;
class Sequence;
struct SequenceLayout;
class VideoIndex;
}  // namespace s4d

namespace s4d::pipeline {

// The files the overlays read from a sequence folder.
overlay::OverlayFiles overlayFilesOf(const SequenceLayout& layout);

// The sequence's stream clocks: the dataset_params.json rule, replaced by the project's
// sync.clock where the annotator synchronised (`store` may be null). Throws FormatError
// naming dataset_params.json when it exists but cannot be read.
StreamClocks sequenceStreamClocks(const Sequence& sequence, ProjectStore* store);

// The video frame shown at master time `masterTime` (the studio's playhead): the frame whose
// timestamp is nearest the video clock's stream time; -1 for an empty index.
int videoFrameAtMasterTime(const VideoIndex& index, const sync::PiecewiseClock& videoClock,
                           double masterTime);

// The LiDAR frame (index into the time-sorted `lidarTimes`) nearest master time
// `masterTime`, or -1 when the nearest is more than `tolerance` seconds away.
int lidarFrameAtMasterTime(const std::vector<double>& lidarTimes, double masterTime,
                           double tolerance);

// Half the median LiDAR period: a video frame farther than that from every LiDAR frame (in a
// gap of the LiDAR stream, or outside it) is shown with none.
double lidarPairingTolerance(const std::vector<double>& lidarTimes);

// The LiDAR frame shown with video frame `videoFrame`: the inverse of videoFrameAtMasterTime
// (within `tolerance` seconds, lidarPairingTolerance; else -1).
int lidarFrameOfVideoFrame(const VideoIndex& index, const sync::PiecewiseClock& videoClock,
                           const std::vector<double>& lidarTimes, int videoFrame,
                           double tolerance);

// The project's 2D tracks as the overlay's boxes (null when there are none: the sequence's
// detection files are drawn then).
std::shared_ptr<const overlay::TrackBoxes> overlayTrackBoxes(const std::vector<Detection>& tracks,
                                                             std::optional<int> performerTrack);

}  // namespace s4d::pipeline
