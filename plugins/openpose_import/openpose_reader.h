#pragma once
// OpenPose's JSON output: one file per frame, "<video>_<frame, 12 digits>_keypoints.json",
// holding {"people": [{"person_id": [id], "pose_keypoints_2d": [x, y, c, ...]}]} with 25
// (BODY_25) or 18 (COCO-18) joints. Joints are remapped to COCO-17; a joint OpenPose did
// not find (c = 0) stays (0, 0, 0). The box bounds the found joints and the score is their
// mean confidence; a person with no joint found is skipped.

#include <QString>
#include <vector>

#include "sloper4d/studio_plugin.h"

namespace s4d::openpose {

enum class BodyLayout { Body25, Coco18 };

struct FrameFileResult {
  std::vector<plugin::PersonDetection> people;
  BodyLayout layout = BodyLayout::Body25;
};

// The frame number of a file name: the last run of digits before "_keypoints" (or before
// the extension). Throws PluginError naming the file when there is none.
int frameOfFileName(const QString& path);

// One frame file; every detection gets `frame`. Throws PluginError naming the file and
// the JSON path of the problem.
FrameFileResult readFrameFile(const QString& path, int frame);

struct FolderResult {
  std::vector<plugin::PersonDetection> detections;  // by frame, then file order
  int files = 0;
  int body25Files = 0, coco18Files = 0;
};

// A folder of frame files (every *_keypoints.json, or every *.json when none has that
// suffix), or a single file. Throws PluginError for an empty folder.
FolderResult readOpenPose(const QString& input);

}  // namespace s4d::openpose
