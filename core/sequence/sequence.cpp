#include "core/sequence/sequence.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/base/log.h"
#include "core/formats/trajectory_io.h"
#include "core/pointcloud/pcd.h"

namespace s4d {
namespace fs = std::filesystem;
namespace {

double rateOf(const std::vector<double>& times) {
  if (times.size() < 2) return 0;
  const double span = times.back() - times.front();
  return span > 0 ? (times.size() - 1) / span : 0;
}

StreamSummary fileSummary(const char* name, const fs::path& path) {
  StreamSummary s;
  s.name = name;
  s.present = !path.empty();
  s.path = path.string();
  return s;
}

}  // namespace

std::shared_ptr<Sequence> Sequence::open(const fs::path& root, const SequenceOpenOptions& options,
                                         JobContext* job) {
  NullJobContext nullJob;
  JobContext& j = job ? *job : nullJob;
  std::shared_ptr<Sequence> seq(new Sequence());
  seq->options_ = options;
  seq->layout_ = discoverSequence(root);
  j.reportProgress(0.05, "listing LiDAR frames");
  seq->scanLidar(j);
  j.reportProgress(0.6, "reading trajectory");
  seq->readTrajectory();
  seq->summarizeOthers();
  j.reportProgress(1.0, "opened");
  log::info("opened sequence ", seq->layout_.root.string(), ": ", seq->lidarTimes_.size(), " LiDAR frames");
  return seq;
}

void Sequence::scanLidar(JobContext& job) {
  StreamSummary s = fileSummary("lidar", layout_.lidarFramesDir);
  if (s.present) {
    std::vector<std::pair<double, fs::path>> frames;
    std::size_t unnamed = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(layout_.lidarFramesDir, ec)) {
      if (e.path().extension() != ".pcd") continue;
      double t;
      if (parseFrameTimestamp(e.path().stem().string(), t)) frames.emplace_back(t, e.path());
      else ++unnamed;
      if (frames.size() % 4096 == 0) job.throwIfCancelled();
    }
    std::sort(frames.begin(), frames.end());
    for (auto& [t, p] : frames) {
      lidarTimes_.push_back(t);
      lidarFiles_.push_back(std::move(p));
    }
    if (unnamed) s.problems.push_back(std::to_string(unnamed) + " PCD files without a timestamp name were skipped");
    if (lidarTimes_.empty()) s.problems.push_back("the folder holds no PCD frames");
    for (std::size_t i = 1; i < lidarTimes_.size(); ++i)
      if (lidarTimes_[i] == lidarTimes_[i - 1]) {
        s.problems.push_back("duplicate frame time " + std::to_string(lidarTimes_[i]));
        break;
      }
    s.count = lidarTimes_.size();
    if (!lidarTimes_.empty()) {
      s.begin = lidarTimes_.front();
      s.end = lidarTimes_.back();
    }
    s.rate = rateOf(lidarTimes_);
  }
  summaries_.push_back(std::move(s));
}

void Sequence::readTrajectory() {
  StreamSummary s = fileSummary("trajectory", layout_.lidarTrajectory);
  if (s.present) {
    try {
      trajectory_ = readSloperTrajectory(layout_.lidarTrajectory);
      s.count = trajectory_.size();
      if (!trajectory_.empty()) {
        s.begin = trajectory_.front().time;
        s.end = trajectory_.back().time;
        std::vector<double> t;
        for (const auto& p : trajectory_) t.push_back(p.time);
        s.rate = rateOf(t);
      }
      if (!lidarTimes_.empty() && trajectory_.size() != lidarTimes_.size())
        s.problems.push_back("trajectory has " + std::to_string(trajectory_.size()) + " poses for " +
                             std::to_string(lidarTimes_.size()) + " LiDAR frames");
    } catch (const Error& e) {
      s.problems.push_back(e.what());
    }
  }
  summaries_.push_back(std::move(s));
}

void Sequence::summarizeOthers() {
  summaries_.push_back(fileSummary("scene_map", layout_.sceneMap));
  summaries_.push_back(fileSummary("video", layout_.video));
  summaries_.push_back(fileSummary("mocap_bvh", layout_.mocapBvh));
  summaries_.push_back(fileSummary("imu_npz", layout_.imuNpz));
  summaries_.push_back(fileSummary("labels", layout_.labels));
  summaries_.push_back(fileSummary("labels_mask", layout_.labelsMask));
  summaries_.push_back(fileSummary("dataset_params", layout_.datasetParams));
  summaries_.push_back(fileSummary("detections_coco", layout_.detectionsCoco));
  summaries_.push_back(fileSummary("detections_mot", layout_.detectionsMot));
}

std::shared_ptr<const PointCloud> Sequence::lidarFrame(std::size_t index) const {
  if (index >= lidarFiles_.size())
    throw InvalidArgument("LiDAR frame " + std::to_string(index) + " out of range (" +
                          std::to_string(lidarFiles_.size()) + " frames)");
  {
    std::lock_guard lock(cacheMutex_);
    for (auto it = cache_.begin(); it != cache_.end(); ++it)
      if (it->first == index) {
        cache_.splice(cache_.begin(), cache_, it);
        return it->second;
      }
  }
  auto cloud = std::make_shared<const PointCloud>(readPcd(lidarFiles_[index]).cloud);
  std::lock_guard lock(cacheMutex_);
  cache_.emplace_front(index, cloud);
  cacheBytes_ += cloud->memoryBytes();
  while (cacheBytes_ > options_.frameCacheBytes && cache_.size() > 1) {
    cacheBytes_ -= cache_.back().second->memoryBytes();
    cache_.pop_back();
  }
  return cloud;
}

std::string Sequence::summaryJson() const {
  nlohmann::json j;
  j["name"] = layout_.name;
  j["root"] = layout_.root.string();
  nlohmann::json streams = nlohmann::json::object();
  for (const auto& s : summaries_) {
    nlohmann::json o;
    o["present"] = s.present;
    o["path"] = s.path;
    o["count"] = s.count;
    o["begin"] = s.begin;
    o["end"] = s.end;
    o["duration"] = s.end - s.begin;
    o["rate"] = s.rate;
    o["problems"] = s.problems;
    streams[s.name] = o;
  }
  j["streams"] = streams;
  j["notes"] = layout_.notes;
  return j.dump(2);
}

std::string Sequence::summaryText() const {
  std::ostringstream out;
  out << "sequence " << layout_.name << " (" << layout_.root.string() << ")\n";
  for (const auto& s : summaries_) {
    out << "  " << s.name << ": ";
    if (!s.present) {
      out << "missing\n";
      continue;
    }
    if (s.count) {
      out << s.count << " items";
      if (s.end > s.begin) out << ", " << (s.end - s.begin) << " s";
      if (s.rate > 0) out << ", " << s.rate << " Hz";
    } else {
      out << s.path;
    }
    out << "\n";
    for (const auto& p : s.problems) out << "    problem: " << p << "\n";
  }
  for (const auto& n : layout_.notes) out << "  note: " << n << "\n";
  return out.str();
}

}  // namespace s4d
