#pragma once
// A sequence's 2D person detections as the tracker takes them, read the same way by the
// studio's Tracks dock and `--headless track`: the COCO results (with skeletons; image ids are
// 0-based video frames) when present, else the MOT file (whose IDs the tracker ignores).
// Qt-free.

#include <string>
#include <vector>

#include "core/model/detection.h"

namespace s4d {
struct SequenceLayout;
}

namespace s4d::pipeline {

enum class DetectionSource { Any, Coco, Mot };

struct SequenceDetections {
  std::vector<Detection> detections;
  std::string file;  // the file they were read from
};

// Throws FormatError naming the file for a broken file or an image id that is not a frame
// number, and naming the sequence folder when the wanted file is missing.
SequenceDetections readSequenceDetections(const SequenceLayout& layout,
                                          DetectionSource source = DetectionSource::Any);

}  // namespace s4d::pipeline
