#include "core/points/sequence_human_segmenter.h"

#include <string>

#include "core/base/error.h"
#include "core/labels/labels.h"
#include "core/pointcloud/pcd.h"

namespace s4d::points {

SegmentationGuide guideFromLabels(const labels::Labels& labels, std::size_t frameCount) {
  SegmentationGuide g;
  g.imuPosition.resize(frameCount);
  g.sensorPosition.resize(frameCount);
  const auto& trans = labels.secondPerson.motion.trans;
  const auto& traj = labels.firstPerson.lidarTraj;
  for (std::size_t k = 0; k < labels.frameNum.size(); ++k) {
    const std::int64_t f = labels.frameNum[k];
    if (f < 0 || static_cast<std::uint64_t>(f) >= frameCount) continue;
    if (k < trans.size() && trans[k].allFinite()) g.imuPosition[f] = trans[k];
    if (k < traj.size()) {
      const Eigen::Vector3d p(traj[k][1], traj[k][2], traj[k][3]);
      if (p.allFinite()) g.sensorPosition[f] = p;
    }
  }
  return g;
}

void SequenceSegmentationOptions::check() const {
  frame.check();
  if (!imuOffset.allFinite()) throw InvalidArgument("segmentation: imuOffset must be finite");
  if (initialPosition && !initialPosition->allFinite())
    throw InvalidArgument("segmentation: the initial position must be finite");
  if (firstFrame < 0) throw InvalidArgument("segmentation: firstFrame must be >= 0");
  if (lastFrame >= 0 && lastFrame < firstFrame)
    throw InvalidArgument("segmentation: lastFrame must be >= firstFrame (or < 0 for the end)");
}

const char* predictionSourceName(PredictionSource s) {
  switch (s) {
    case PredictionSource::Tracked:
      return "tracked";
    case PredictionSource::Imu:
      return "imu";
    case PredictionSource::Initial:
      return "initial";
    case PredictionSource::None:
      break;
  }
  return "none";
}

std::vector<HumanPointsFrame> SequenceSegmentation::asFileFrames() const {
  std::vector<HumanPointsFrame> out;
  out.reserve(frames.size());
  for (const SegmentedFrame& f : frames) {
    HumanPointsFrame h;
    h.frameId = f.frameId;
    h.pcd = f.pcd;
    h.indices = f.segment.indices;
    h.added = f.segment.added;
    h.valid = f.segment.valid;
    h.reason = f.segment.reason;
    out.push_back(std::move(h));
  }
  return out;
}

SequenceSegmentation segmentSequence(const std::vector<std::filesystem::path>& framePaths,
                                     const SegmentationGuide& guide,
                                     const SequenceSegmentationOptions& options, JobContext& job) {
  options.check();
  SequenceSegmentation out;
  const auto count = static_cast<std::int64_t>(framePaths.size());
  const std::int64_t last =
      options.lastFrame < 0 ? count - 1 : std::min(options.lastFrame, count - 1);
  if (options.firstFrame > last) return out;
  out.frames.reserve(static_cast<std::size_t>(last - options.firstFrame + 1));
  auto at = [](const std::vector<std::optional<Eigen::Vector3d>>& v, std::int64_t i) {
    return i >= 0 && static_cast<std::size_t>(i) < v.size() ? v[i] : std::nullopt;
  };

  // The last valid segment: its frame and centroid, the IMU position then.
  std::optional<Eigen::Vector3d> lastCentroid, lastImu;
  Eigen::Vector3d imuOffset = options.imuOffset;  // centroid - IMU, learned from valid frames
  PcdReadOptions read;
  read.dropNaN = false;  // indices refer to the file's points, NaNs included
  for (std::int64_t i = options.firstFrame; i <= last; ++i) {
    job.throwIfCancelled();
    const std::filesystem::path& path = framePaths[static_cast<std::size_t>(i)];
    if (path.empty()) {  // a gap: the prediction carries on over it through the IMU
      out.gaps.push_back(i);
      continue;
    }
    SegmentedFrame f;
    f.frameId = i;
    f.pcd = path.filename().string();
    const auto imu = at(guide.imuPosition, i);
    if (i == options.firstFrame && options.initialPosition) {
      f.predicted = *options.initialPosition;
      f.source = PredictionSource::Initial;
    } else if (lastCentroid && imu && lastImu) {
      f.predicted = *lastCentroid + (*imu - *lastImu);
      f.source = PredictionSource::Tracked;
    } else if (lastCentroid) {
      f.predicted = *lastCentroid;  // no IMU here: the performer is assumed still
      f.source = PredictionSource::Tracked;
    } else if (imu) {
      f.predicted = *imu + imuOffset;
      f.source = PredictionSource::Imu;
    }
    if (f.source == PredictionSource::None) {
      f.segment.reason = "no prediction of the performer's position (no IMU motion)";
    } else {
      const PcdReadResult pcd = readPcd(path, read);
      f.framePoints = pcd.cloud.size();
      const auto sensor = options.rangeScaledTolerance ? at(guide.sensorPosition, i) : std::nullopt;
      f.segment = segmentHuman(pcd.cloud, f.predicted, options.frame, sensor);
    }
    if (f.segment.valid) {
      lastCentroid = f.segment.centroid;
      lastImu = imu;
      if (imu) imuOffset = f.segment.centroid - *imu;
      ++out.validFrames;
    }  // when lost, the prediction follows the IMU from the last valid segment
    out.totalIndices += f.segment.indices.size();
    out.frames.push_back(std::move(f));
    job.reportProgress(double(i - options.firstFrame + 1) / double(last - options.firstFrame + 1),
                       "segmenting the performer's points");
  }
  return out;
}

}  // namespace s4d::points
