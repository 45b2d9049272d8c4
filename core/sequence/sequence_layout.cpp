#include "core/sequence/sequence_layout.h"

#include <algorithm>
#include <cctype>

#include "core/base/error.h"
#include "core/pointcloud/lidar_frame_folder.h"

namespace s4d {
namespace fs = std::filesystem;
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

bool hasExtension(const fs::path& p, std::initializer_list<const char*> exts) {
  const std::string e = lower(p.extension().string());
  for (const char* x : exts)
    if (e == x) return true;
  return false;
}

// The entries directly in `dir` with one of the extensions, sorted by name. Whatever their
// type: a folder or a FIFO named like the file is picked, so that reading it names the
// problem ("is a FIFO, not a regular file") instead of the file being reported missing.
std::vector<fs::path> filesIn(const fs::path& dir, std::initializer_list<const char*> exts) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (hasExtension(e.path(), exts)) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// Prefers a file whose name contains `hint`, else the first; notes when there were several.
fs::path pick(const std::vector<fs::path>& files, const std::string& hint, const char* what,
              std::vector<std::string>& notes) {
  if (files.empty()) return {};
  for (const auto& f : files)
    if (!hint.empty() && f.filename().string().find(hint) != std::string::npos) return f;
  if (files.size() > 1)
    notes.push_back(std::string("several ") + what + " files; using " +
                    files.front().filename().string());
  return files.front();
}

}  // namespace

SequenceLayout discoverSequence(const fs::path& rootIn) {
  std::error_code ec;
  if (!fs::is_directory(rootIn, ec))
    throw FormatError(rootIn.string(), "not a directory (a sequence is a folder)");
  SequenceLayout l;
  l.root = fs::weakly_canonical(rootIn, ec);
  if (ec) l.root = rootIn;
  l.name = l.root.filename().string();
  if (l.name.empty()) l.name = l.root.parent_path().filename().string();
  auto& notes = l.notes;

  const fs::path lidar = l.root / "lidar_data";
  // A PCD named by its capture time is a LiDAR frame, never a scene map.
  const auto isFrameFile = [](const fs::path& f) {
    return lower(f.extension().string()) == ".pcd" && parseFrameTime(f.stem().string());
  };
  const auto lidarFiles = filesIn(lidar, {".ply", ".pcd"});
  if (fs::is_directory(lidar / "lidar_frames_rot", ec))
    l.lidarFramesDir = lidar / "lidar_frames_rot";
  else if (std::any_of(lidarFiles.begin(), lidarFiles.end(), isFrameFile))
    l.lidarFramesDir = lidar;  // raw exports put the timed frames directly in lidar_data/
  else
    notes.push_back("no LiDAR frames (lidar_data/lidar_frames_rot/ or lidar_data/<t>.pcd)");
  if (fs::exists(fs::symlink_status(lidar / "lidar_trajectory.txt", ec)))
    l.lidarTrajectory = lidar / "lidar_trajectory.txt";
  else
    notes.push_back("no LiDAR trajectory (lidar_data/lidar_trajectory.txt)");
  // `map --mesh` writes <seq>_mesh.ply beside the map: a surface mesh is never the scene map.
  auto mapFiles = lidarFiles;
  std::erase_if(mapFiles, [&](const fs::path& f) {
    return f.filename().string().ends_with("_mesh.ply") || isFrameFile(f);
  });
  l.sceneMap = pick(mapFiles, "frames", "scene map", notes);
  if (l.sceneMap.empty()) notes.push_back("no scene map (lidar_data/*.ply)");

  l.video =
      pick(filesIn(l.root / "rgb_data", {".mp4", ".mov", ".mkv", ".avi"}), l.name, "video", notes);
  if (l.video.empty()) notes.push_back("no video (rgb_data/*.MP4)");
  l.mocapBvh = pick(filesIn(l.root / "mocap_data", {".bvh"}), "second", "BVH", notes);
  l.imuNpz = pick(filesIn(l.root / "mocap_data", {".npz"}), "", "IMU npz", notes);

  const auto pkls = filesIn(l.root, {".pkl"});
  for (const auto& p : pkls) {
    const std::string n = p.filename().string();
    if (n.size() >= 15 && n.compare(n.size() - 15, 15, "_labels_mask.pkl") == 0)
      l.labelsMask = p;
    else if (n.size() >= 11 && n.compare(n.size() - 11, 11, "_labels.pkl") == 0)
      l.labels = p;
  }
  if (l.labels.empty()) notes.push_back("no labels (<seq>_labels.pkl)");
  if (fs::exists(fs::symlink_status(l.root / "dataset_params.json", ec)))
    l.datasetParams = l.root / "dataset_params.json";

  // Detections: <seq>_*coco*.json / <seq>_*mot*.txt beside the labels, or in detections/.
  auto withWord = [](std::vector<fs::path> files, const char* word) {
    std::erase_if(files, [word](const fs::path& f) {
      return f.filename().string().find(word) == std::string::npos;
    });
    return files;
  };
  l.detectionsCoco =
      pick(withWord(filesIn(l.root, {".json"}), "coco"), "detections", "COCO detection", notes);
  if (l.detectionsCoco.empty())
    l.detectionsCoco =
        pick(filesIn(l.root / "detections", {".json"}), "coco", "COCO detection", notes);
  l.detectionsMot =
      pick(withWord(filesIn(l.root, {".txt"}), "mot"), "tracks", "MOT detection", notes);
  if (l.detectionsMot.empty())
    l.detectionsMot = pick(filesIn(l.root / "detections", {".txt"}), "mot", "MOT detection", notes);
  if (fs::is_directory(l.root / "ground_truth", ec)) l.groundTruthDir = l.root / "ground_truth";
  return l;
}

}  // namespace s4d
