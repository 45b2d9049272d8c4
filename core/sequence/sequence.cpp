#include "core/sequence/sequence.h"
#include "core/base/json_text.h"

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/base/log.h"
#include "core/formats/trajectory_io.h"
#include "core/pointcloud/lidar_frame_folder.h"
#include "core/sequence/stream_summaries.h"

namespace s4d {
namespace fs = std::filesystem;

std::shared_ptr<Sequence> Sequence::open(const fs::path& root, const SequenceOpenOptions& options,
                                         JobContext* job) {
  NullJobContext nullJob;
  JobContext& j = job ? *job : nullJob;
  std::shared_ptr<Sequence> seq(new Sequence());
  seq->options_ = options;
  seq->layout_ = discoverSequence(root);
  j.reportProgress(0.05, "listing LiDAR frames");
  seq->scanLidar();
  j.throwIfCancelled();
  j.reportProgress(0.3, "reading trajectory");
  seq->readTrajectory();
  seq->pairLidar();
  if (options.summarizeStreams) {
    SubJobContext sub(j, 0.4, 1.0);
    seq->summarizeOthers(sub);
  }
  j.reportProgress(1.0, "opened");
  log::info("opened sequence ", seq->layout_.root.string(), ": ", seq->timeline_.size(),
            " LiDAR frames", seq->timeline_.gaps.empty() ? "" : ", ", seq->timeline_.gapText());
  return seq;
}

void Sequence::scanLidar() {
  StreamSummary s = summarizePresence("lidar", layout_.lidarFramesDir);
  if (s.present) {
    try {
      LidarFrameFolderOptions o;
      o.cacheBytes = options_.frameCacheBytes;
      lidar_ = std::make_shared<LidarFrameFolder>(layout_.lidarFramesDir, o);
      std::vector<double> times;
      for (const auto& e : lidar_->entries()) times.push_back(e.time);
      if (!lidar_->skippedNames().empty())
        s.problems.push_back(std::to_string(lidar_->skippedNames().size()) +
                             " PCD files without a timestamp name were skipped (e.g. " +
                             lidar_->skippedNames().front() + ")");
      if (times.empty()) s.problems.push_back("the folder holds no PCD frames");
      setTimes(s, times);
    } catch (const Error& e) {
      s.problems.push_back(e.what());
    }
  }
  summaries_.push_back(std::move(s));
}

void Sequence::readTrajectory() {
  StreamSummary s = summarizePresence("trajectory", layout_.lidarTrajectory);
  if (s.present) {
    try {
      trajectory_ = readSloperTrajectory(layout_.lidarTrajectory);
      std::vector<double> t;
      for (const auto& p : trajectory_) t.push_back(p.time);
      setTimes(s, t);
      if (t.empty()) {  // there but empty: not a clock either
        trajectoryProblem_ = "holds no poses";
        s.problems.push_back(trajectoryProblem_);
      }
      for (std::size_t i = 1; i < t.size(); ++i)
        if (!(t[i] > t[i - 1])) {  // unusable as the frames' clock: the PCD names are used
          trajectoryProblem_ = "pose " + std::to_string(i) +
                               " is not later than the one before (t=" + std::to_string(t[i]) + ")";
          s.problems.push_back(trajectoryProblem_ + "; the trajectory is not used");
          trajectory_.clear();
          break;
        }
    } catch (const FormatError& e) {
      trajectoryProblem_ = e.problem();
      s.problems.push_back(e.what());
    } catch (const Error& e) {
      trajectoryProblem_ = e.what();
      s.problems.push_back(e.what());
    }
  }
  summaries_.push_back(std::move(s));
}

void Sequence::pairLidar() {
  if (!lidar_) {  // no frame folder: the trajectory alone is the clock, and no frame is missing
    for (const auto& p : trajectory_) timeline_.times.push_back(p.time);
    timeline_.fileOfSlot.assign(timeline_.times.size(), -1);
    timeline_.period = medianFramePeriod(timeline_.times);
    return;
  }
  std::vector<double> fileTimes;
  for (const auto& e : lidar_->entries()) fileTimes.push_back(e.time);
  timeline_ = pairLidarFrames(fileTimes, trajectory_);  // an empty folder: every frame a gap
  if (fileTimes.empty()) return;  // the lidar summary says "the folder holds no PCD frames"
  StreamSummary& lidar = summaries_.front();
  if (!timeline_.gaps.empty()) {
    lidar.problems.push_back(timeline_.gapText() + " (no PCD file at that time)");
    log::warning(layout_.lidarFramesDir.string(), ": ", timeline_.gapText());
  }
  for (const std::size_t i : timeline_.unmatchedFiles)
    unmatchedNames_.push_back(lidar_->entry(i).path.filename().string());
  if (!timeline_.unmatchedFiles.empty()) {
    const std::string what =
        std::to_string(timeline_.unmatchedFiles.size()) + " PCD files match no " +
        (trajectory_.empty() ? "frame time (duplicates)" : "trajectory pose") +
        " and are not used (e.g. " +
        lidar_->entry(timeline_.unmatchedFiles.front()).path.filename().string() + ")";
    lidar.problems.push_back(what);
    log::warning(layout_.lidarFramesDir.string(), ": ", what);
  }
}

void Sequence::summarizeOthers(JobContext& job) {
  const std::pair<const char*, fs::path> files[] = {{"scene_map", layout_.sceneMap},
                                                    {"video", layout_.video},
                                                    {"mocap_bvh", layout_.mocapBvh},
                                                    {"imu_npz", layout_.imuNpz},
                                                    {"labels", layout_.labels},
                                                    {"labels_mask", layout_.labelsMask},
                                                    {"dataset_params", layout_.datasetParams},
                                                    {"detections_coco", layout_.detectionsCoco},
                                                    {"detections_mot", layout_.detectionsMot}};
  int done = 0;
  for (const auto& [name, path] : files) {
    job.throwIfCancelled();
    job.reportProgress(done++ / 9.0, std::string("reading ") + name);
    const bool skip = !options_.summarizeVideo && std::string_view(name) == "video";
    summaries_.push_back(skip ? summarizePresence(name, path) : summarizeStream(name, path));
  }
}

std::shared_ptr<const PointCloud> Sequence::lidarFrame(std::size_t index) const {
  if (index >= timeline_.size())
    throw InvalidArgument("LiDAR frame " + std::to_string(index) + " out of range (" +
                          std::to_string(lidarFrameCount()) + " frames)");
  if (!timeline_.hasFile(index)) {
    throw FormatError(layout_.lidarFramesDir.string(),
                      "LiDAR frame " + std::to_string(index) +
                          " (t=" + frameTimeText(timeline_.times[index]) +
                          ") is a gap: no PCD file at that time");
  }
  return lidar_->frame(std::size_t(timeline_.fileOfSlot[index]));
}

const fs::path& Sequence::lidarFramePath(std::size_t index) const {
  static const fs::path none;
  if (index >= timeline_.size())
    throw InvalidArgument("LiDAR frame " + std::to_string(index) + " out of range");
  return timeline_.hasFile(index) ? lidar_->entry(std::size_t(timeline_.fileOfSlot[index])).path
                                  : none;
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
  j["lidar_frames"] = timeline_.size();
  j["lidar_gaps"] = timeline_.gaps;
  j["notes"] = layout_.notes;
  return jsonText(j, 2);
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
