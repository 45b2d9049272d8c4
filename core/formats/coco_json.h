#pragma once
// COCO person keypoints JSON: the ground-truth layout (images, annotations, categories with
// keypoint names and skeleton) and the two results layouts (lists of
// {image_id, category_id, keypoints[51], score} or {image_id, category_id, bbox, score}).
// Boxes become corners (COCO bbox is [x, y, width, height]); keypoints are 17 x (x, y, v).
// Errors name the file and the JSON path: "annotations[3].bbox[2]: expected a number".

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/model/detection.h"

namespace s4d {

struct CocoImage {
  std::int64_t id = 0;
  std::string fileName;
  int width = 0, height = 0;
};

struct CocoCategory {
  int id = 0;
  std::string name, supercategory;
  std::vector<std::string> keypointNames;
  std::vector<std::array<int, 2>> skeleton;  // 0-based joint indices (the file's are 1-based)
};

struct CocoAnnotation {
  Detection detection;  // frame from the image id (see CocoReadOptions), score 1
  std::int64_t id = 0, imageId = 0;
  int categoryId = 0;
  bool isCrowd = false;
  double area = 0;
  int numKeypoints = 0;
};

struct CocoKeypointsFile {
  std::vector<CocoImage> images;
  std::vector<CocoCategory> categories;
  std::vector<CocoAnnotation> annotations;  // file order
};

struct CocoReadOptions {
  // image id -> 0-based frame. Empty: the index of the image id among the file's image ids
  // in ascending order (the images list for ground truth, the ids present for results). An
  // id missing from a non-empty map is a FormatError.
  std::unordered_map<std::int64_t, int> frameOfImage;
};

CocoKeypointsFile readCocoKeypoints(const std::filesystem::path& path,
                                    const CocoReadOptions& options = {});

struct CocoResult {
  // box: the bbox when present, else the bounds of the keypoints with v > 0 (all zero when
  // none); hasKeypoints when the entry has keypoints.
  Detection detection;
  std::int64_t imageId = 0;
  int categoryId = 1;
};

// Either results layout (each entry needs bbox or keypoints, and a score).
std::vector<CocoResult> readCocoResults(const std::filesystem::path& path,
                                        const CocoReadOptions& options = {});

struct CocoResultsWriteOptions {
  bool writeBoxes = true;      // "bbox" [x, y, w, h]
  bool writeKeypoints = true;  // "keypoints" for detections that have them
  int decimals = 3;            // box and keypoint values rounded to this many decimals
};
// A JSON list in the results layout, written atomically.
void writeCocoResults(const std::filesystem::path& path, const std::vector<CocoResult>& results,
                      const CocoResultsWriteOptions& options = {});

// Pairs detections with the image ids of their frames. Throws InvalidArgument for a frame
// outside imageIdOfFrame.
std::vector<CocoResult> cocoResultsFromDetections(const std::vector<Detection>& detections,
                                                  const std::vector<std::int64_t>& imageIdOfFrame,
                                                  int categoryId = 1);

}  // namespace s4d
