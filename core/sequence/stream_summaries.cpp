#include "core/sequence/stream_summaries.h"

#include <cstring>
#include <fstream>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/formats/bvh.h"
#include "core/formats/coco_json.h"
#include "core/formats/mot_text.h"
#include "core/labels/dataset_params.h"
#include "core/labels/label_masks.h"
#include "core/labels/labels.h"
#include "core/npz/npz.h"
#include "core/pointcloud/pcd_header.h"
#include "core/pointcloud/ply_header.h"
#include "core/video/video_reader.h"

namespace s4d {
namespace fs = std::filesystem;
namespace {

void summarizeVideo(StreamSummary& s, const fs::path& path) {
  VideoReaderOptions o;
  VideoReader reader(path, o);
  const VideoInfo& info = reader.info();
  s.count = static_cast<std::size_t>(info.frameCount);
  s.begin = 0;
  s.end = info.durationSeconds;
  s.rate = info.fps;
}

void summarizeBvh(StreamSummary& s, const fs::path& path) {
  const BvhMotion m = readBvh(path);
  s.count = static_cast<std::size_t>(m.frameCount);
  s.end = m.frameCount * m.frameTime;
  s.rate = m.frameTime > 0 ? 1.0 / m.frameTime : 0;
}

void summarizeNpz(StreamSummary& s, const fs::path& path) {
  NpzReader npz(path);
  if (!npz.contains("poses"))
    s.problems.push_back("no 'poses' array");
  else {
    const NpyArray poses = npz.read("poses");
    poses.expectShape({-1, 72});
    s.count = static_cast<std::size_t>(poses.shape().at(0));
  }
  if (!npz.contains("trans")) s.problems.push_back("no 'trans' array");
}

void summarizeLabels(StreamSummary& s, const fs::path& path) {
  const labels::Labels l = labels::readLabels(path);
  s.count = l.frameNum.size();
  s.rate = l.framerate;
  if (s.rate > 0 && s.count > 1) s.end = (s.count - 1) / s.rate;
}

void summarizeDetections(StreamSummary& s, const fs::path& path, bool coco) {
  if (coco) {
    try {
      s.count = readCocoResults(path).size();
    } catch (const FormatError&) {
      s.count = readCocoKeypoints(path).annotations.size();  // the ground-truth layout
    }
  } else {
    s.count = readMot(path).size();
  }
}

std::size_t plyVertexCount(const fs::path& path) {
  requireRegularFile(path);
  std::ifstream in(path, std::ios::binary);
  std::string head(64 * 1024, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  const PlyHeader h = parsePlyHeader(path.string(), head);
  const PlyElement* v = h.element("vertex");
  return v ? static_cast<std::size_t>(v->count) : 0;
}

}  // namespace

StreamSummary summarizePresence(const char* name, const fs::path& path) {
  StreamSummary s;
  s.name = name;
  s.present = !path.empty();
  s.path = path.string();
  return s;
}

void setTimes(StreamSummary& s, const std::vector<double>& times) {
  s.count = times.size();
  if (times.empty()) return;
  s.begin = times.front();
  s.end = times.back();
  const double span = s.end - s.begin;
  s.rate = times.size() > 1 && span > 0 ? (times.size() - 1) / span : 0;
}

StreamSummary summarizeStream(const char* name, const fs::path& path) {
  StreamSummary s = summarizePresence(name, path);
  if (!s.present) return s;
  try {
    if (!std::strcmp(name, "video"))
      summarizeVideo(s, path);
    else if (!std::strcmp(name, "mocap_bvh"))
      summarizeBvh(s, path);
    else if (!std::strcmp(name, "imu_npz"))
      summarizeNpz(s, path);
    else if (!std::strcmp(name, "labels"))
      summarizeLabels(s, path);
    else if (!std::strcmp(name, "labels_mask"))
      s.count = labels::readLabelMasks(path).masks.size();
    else if (!std::strcmp(name, "dataset_params"))
      (void)labels::readDatasetParams(path);
    else if (!std::strcmp(name, "detections_coco"))
      summarizeDetections(s, path, true);
    else if (!std::strcmp(name, "detections_mot"))
      summarizeDetections(s, path, false);
    else if (!std::strcmp(name, "scene_map")) {
      // Only the header: maps can hold tens of millions of points.
      if (path.extension() == ".pcd")
        s.count = readPcdHeader(path).points;
      else
        s.count = plyVertexCount(path);
    }
  } catch (const std::exception& e) {
    s.problems.push_back(e.what());
  }
  return s;
}

}  // namespace s4d
