#include "core/pipeline/sequence_extras.h"
#include "core/pipeline/video_overlay.h"

#include <filesystem>

#include "core/labels/dataset_params.h"
#include "core/mocap/bvh_to_smpl.h"
#include "core/sequence/sequence.h"
#include "core/sync/jump_peaks.h"

namespace s4d::pipeline {
namespace {

void addFootCurves(const overlay::OverlayInputs& in, const std::vector<double>& lidarTimes,
                   SequenceExtras& out) {
  // The labels' motion rows are LiDAR frames: give each its master time, then let forward
  // kinematics place the ankles.
  SmplMotion m;
  for (std::size_t f = 0; f < in.motionIndexOfLidarFrame.size() && f < lidarTimes.size(); ++f) {
    const int row = in.motionIndexOfLidarFrame[f];
    if (row < 0) continue;
    m.poses.push_back(in.performerMotion.poses[static_cast<std::size_t>(row)]);
    m.trans.push_back(in.performerMotion.trans[static_cast<std::size_t>(row)]);
    m.times.push_back(lidarTimes[f]);
  }
  if (m.poses.empty() || !in.body) return;
  m.betas = in.performerMotion.betas;
  const sync::FootHeights feet = sync::computeFootHeights(*in.body, m);
  out.leftFoot = {feet.times, feet.left};
  out.rightFoot = {feet.times, feet.right};
}

// The mocap npz's own samples (100 Hz), so short jumps are not undersampled at LiDAR rate.
void addNpzFootCurves(const overlay::OverlayInputs& in, const std::filesystem::path& npz,
                      SequenceExtras& out) {
  if (npz.empty() || !in.body) return;
  const SmplMotion m = mocap::readSmplMotionNpz(npz);
  if (m.poses.empty()) return;
  out.imuRate = m.framerate;
  const sync::FootHeights feet = sync::computeFootHeights(*in.body, m);
  out.imuLeftFoot = {feet.times, feet.left};
  out.imuRightFoot = {feet.times, feet.right};
}

}  // namespace

SequenceExtras loadSequenceExtras(const Sequence& seq, JobContext& job) {
  SequenceExtras out;
  const SequenceLayout& layout = seq.layout();
  const auto& lidarTimes = seq.lidarTimes();
  std::unique_ptr<labels::DatasetParams> params;
  if (!layout.datasetParams.empty()) {
    try {
      params =
          std::make_unique<labels::DatasetParams>(labels::readDatasetParams(layout.datasetParams));
      if (params->mocapFramerate && *params->mocapFramerate > 0)
        out.imuRate = *params->mocapFramerate;
    } catch (const std::exception& e) {
      out.problems.push_back(e.what());
    }
  }
  out.defaultClocks =
      defaultStreamClocks(params.get(), lidarTimes.empty() ? 0.0 : lidarTimes.front());
  for (const auto& s : seq.summaries())
    if (s.name == "imu_npz" && s.present) out.imuFrames = static_cast<int>(s.count);
  job.reportProgress(0.1, "reading overlays");
  job.throwIfCancelled();
  try {
    auto in = std::make_shared<overlay::OverlayInputs>(overlay::loadOverlayInputs(
        overlayFilesOf(layout), seq.lidarTrajectory(), seq.lidarFrameCount()));
    for (const auto& note : in->notes) out.problems.push_back(note);
    job.reportProgress(0.7, "foot heights");
    job.throwIfCancelled();
    addFootCurves(*in, lidarTimes, out);
    try {
      addNpzFootCurves(*in, layout.imuNpz, out);
    } catch (const Cancelled&) {
      throw;
    } catch (const std::exception& e) {
      out.problems.push_back(e.what());
    }
    for (std::size_t f = 0; f < in->performerPoints.size() && f < lidarTimes.size(); ++f) {
      out.performerPoints.times.push_back(lidarTimes[f]);
      out.performerPoints.values.push_back(static_cast<double>(in->performerPoints[f].size()));
    }
    out.overlay = std::move(in);
  } catch (const Cancelled&) {
    throw;
  } catch (const std::exception& e) {
    out.problems.push_back(e.what());
  }
  return out;
}

}  // namespace s4d::pipeline
