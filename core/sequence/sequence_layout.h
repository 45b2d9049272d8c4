#pragma once
// Where the parts of a SLOPER4D sequence folder are (FORMATS.md). Discovery only looks at
// names; nothing is read. Any part may be missing: the studio opens what is there and
// says what is not.

#include <filesystem>
#include <string>
#include <vector>

namespace s4d {

struct SequenceLayout {
  std::filesystem::path root;
  std::string name;  // the folder name, e.g. seq002_football_001

  std::filesystem::path lidarFramesDir;  // lidar_data/lidar_frames_rot/ (else lidar_data/<t>.pcd)
  std::filesystem::path lidarTrajectory; // lidar_data/lidar_trajectory.txt
  std::filesystem::path sceneMap;        // lidar_data/<seq>_<N>frames.ply (or any .ply/.pcd there)
  std::filesystem::path video;           // rgb_data/<seq>.MP4
  std::filesystem::path mocapBvh;        // mocap_data/*.bvh
  std::filesystem::path imuNpz;          // mocap_data/*.npz (poses, trans)
  std::filesystem::path labels;          // <seq>_labels.pkl
  std::filesystem::path labelsMask;      // <seq>_labels_mask.pkl
  std::filesystem::path datasetParams;   // dataset_params.json
  std::filesystem::path detectionsCoco;  // <seq>_detections_coco.json or detections/*.json
  std::filesystem::path detectionsMot;   // <seq>_tracks_mot.txt or detections/*.txt
  std::filesystem::path groundTruthDir;  // ground_truth/ (synthetic sequences)

  // Human-readable notes on what is missing or ambiguous.
  std::vector<std::string> notes;

  // Default project file: <seq>/<seq>.s4dproj.
  std::filesystem::path defaultProjectFile() const { return root / (name + ".s4dproj"); }
};

// Throws FormatError if `root` is not a readable directory.
SequenceLayout discoverSequence(const std::filesystem::path& root);

}  // namespace s4d
