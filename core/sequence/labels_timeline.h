#pragma once
// A labels file against the capture's LiDAR frames (lidar_timeline.h): row k of the labels
// belongs to LiDAR frame frame_num[k], and when the row carries its time (first_person lidar_traj,
// column t) that time must be the frame's. A labels file made from a PCD list that had a frame
// more or less than the folder has now fails here instead of pairing every later row with the
// wrong frame.

#include <string>

#include "core/sequence/lidar_timeline.h"

namespace s4d {
namespace labels {
struct Labels;
}
class Sequence;

// Throws FormatError(labelsFile, ...) naming the first row whose frame is not a LiDAR frame of
// the capture or whose time is not its frame's (beyond the timeline's tolerance).
void requireLabelsOnTimeline(const labels::Labels& labels, const std::string& labelsFile,
                             const LidarTimeline& timeline);

// Throws FormatError naming the file when the frames cannot be paired: lidar_trajectory.txt is
// present but unreadable (or its times do not increase), the frame folder holds no frame, or a
// PCD file matches no frame of the capture (its time is no trajectory pose's, or repeats
// another file's: a count that time cannot resolve). Gaps are not an error.
void requireLidarPairing(const Sequence& sequence);

}  // namespace s4d
