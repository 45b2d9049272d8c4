#pragma once
// Per-frame human point indices as a JSON file: the generator's ground_truth/human_points.json
// ([{"frame_id", "pcd", "indices"}, ...]) and the segmenter's <seq>/<seq>_human_points.json,
// which adds "valid", "reason" and, after edits, "added" points. Readers take either.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace s4d::points {

struct HumanPointsFrame {
  std::int64_t frameId = 0;            // index into the time-sorted PCD list
  std::string pcd;                     // file name of the frame ("1634710215_123.pcd")
  std::vector<std::uint32_t> indices;  // into that PCD's points
  std::vector<Eigen::Vector3f> added;  // annotator-added points (world coordinates)
  bool valid = true;                   // absent in the file = true (the generator's truth)
  std::string reason;                  // why invalid
};

// Throws FormatError naming the file and the entry for bad JSON, a wrong shape, negative or
// non-integer indices, or non-finite added points.
std::vector<HumanPointsFrame> readHumanPoints(const std::filesystem::path& path);
// Atomic write (writeFileAtomic). Entries are written in the order given.
void writeHumanPoints(const std::filesystem::path& path,
                      const std::vector<HumanPointsFrame>& frames);

// <seq>/<seq>_human_points.json for a sequence folder.
std::filesystem::path humanPointsPath(const std::filesystem::path& sequenceRoot);

}  // namespace s4d::points
