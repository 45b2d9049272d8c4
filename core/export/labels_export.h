#pragma once
// `<seq>_labels.pkl` of the export, in the SLOPER4D layout (FORMATS.md), built from the
// sequence's labels with:
//   second_person opt_pose / opt_trans  the current motion (accepted fits, IMU elsewhere)
//   RGB_frames bbox                     the performer's track (track.performer) where the
//                                       project has one, [] where that track has no box
//   RGB_frames cam_pose                 lidar2cam * world2lidar of the LiDAR pose nearest
//                                       each frame's lidar_tstamps (calibration of the project)
//   RGB_info                            the project's calibration
//   second_person point_clouds          the segmentation <seq>/<seq>_human_points.json when
//                                       present (point indices into each PCD frame), with the
//                                       project's human.points edits; else the labels' own

#include <filesystem>

#include "core/base/job.h"
#include "core/export/export_inputs.h"

namespace s4d {

// The labels as exported (no file written). Throws FormatError naming the file for a bad
// segmentation file (unknown frame, index out of range of its PCD frame).
labels::Labels buildExportLabels(const ExportInputs& in, JobContext& job);

// Writes buildExportLabels() atomically to `path`.
void exportLabels(const ExportInputs& in, const std::filesystem::path& path, JobContext& job);

}  // namespace s4d
