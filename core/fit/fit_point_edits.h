#pragma once
// The annotator's human-point edits (project frame items annotation_kinds::kHumanPointEdit,
// track 0: {"removed": [PCD point indices], "added": [[x, y, z]], "invalid": bool}) applied
// to a fit input, so a fit from a project sees the points the annotator left. The caller
// reads the edits from the project (the fit module stays free of the project store).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/fit/fit_input.h"
#include "core/model/point_cloud.h"

namespace s4d::fit {

struct HumanPointEdit {
  std::int64_t frameId = 0;  // LiDAR frame (labels frame_num, PCD index)
  std::string json;          // the frame item's value
};

struct PointEditOptions {
  // "removed" names points of the PCD frame; a label point within this distance (metres) of
  // a removed PCD point is that point (labels store float copies of the PCD coordinates).
  double matchTolerance = 1e-4;
};

struct PointEditStats {
  int framesEdited = 0, framesInvalid = 0;
  std::size_t pointsRemoved = 0, pointsAdded = 0;
};

// The decoded PCD frame of a LiDAR frame id (only called for edits that remove points).
using LidarFrameLoader = std::function<std::shared_ptr<const PointCloud>(std::int64_t frameId)>;

// Applies every edit whose frame is in input.frameIds: removed points dropped, added points
// appended, an invalid frame left without points (no data term there). `where` names the
// project file in errors. Throws FormatError(where, ...) for bad JSON, a removed index
// outside its PCD frame or an edit of a frame the input does not have.
PointEditStats applyHumanPointEdits(FitInput& input, const std::vector<HumanPointEdit>& edits,
                                    const LidarFrameLoader& lidarFrame, const std::string& where,
                                    const PointEditOptions& options = {});

// A loader over <seq>/lidar_data/lidar_frames_rot (opened on first use). Throws FormatError
// naming the sequence when it has no LiDAR frame folder or the id is not a frame.
LidarFrameLoader sequenceLidarFrameLoader(const std::filesystem::path& sequenceDir);

}  // namespace s4d::fit
