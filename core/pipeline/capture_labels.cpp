#include "core/pipeline/capture_labels.h"
#include "core/pipeline/stream_clocks.h"

#include <cmath>

#include "core/base/error.h"
#include "core/body/body_model.h"
#include "core/body/lbs.h"
#include "core/body/procedural_body.h"
#include "core/calib/calibration_session.h"
#include "core/mapping/map_input.h"
#include "core/mocap/bvh_to_smpl.h"
#include "core/points/human_points_io.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"
#include "core/sequence/sequence_layout.h"
#include "core/sync/sync_session.h"

namespace s4d::pipeline {
namespace fs = std::filesystem;
namespace {

// The default before sync: mocap time 0 is the first LiDAR frame.
sync::PiecewiseClock startsWithLidar(double firstLidarTime) {
  sync::PiecewiseClock c;
  c.segments.push_back({0.0, sync::ClockModel{firstLidarTime, 0.0}});
  return c;
}

// R_WI is fitted (alignImuToPerformer) from the IMU's SMPL translation to the centroid of the
// performer's LiDAR points, i.e. the pelvis: the pelvis goes to R * trans + t and the body turns
// by R about it (orient' = R * orient). The pelvis is trans + J0 (SMPL), so
// trans' = R * trans + t - J0: a rigid motion of the whole body.
void place(const Eigen::Isometry3d& imuToWorld, const Eigen::Vector3d& restPelvis, SmplPose& pose,
           Eigen::Vector3d& trans) {
  const Eigen::Vector3d aa(pose[0], pose[1], pose[2]);
  const Eigen::AngleAxisd out(Eigen::Matrix3d(imuToWorld.linear() * rodrigues(aa)));
  const Eigen::Vector3d v = out.axis() * out.angle();
  for (int k = 0; k < 3; ++k) pose[std::size_t(k)] = v[k];
  trans = imuToWorld * trans - restPelvis;
}

std::vector<points::HumanPointsFrame> performerPoints(const CaptureLabelsRequest& r,
                                                      const mapping::MapInput& input,
                                                      const points::SegmentationGuide& guide,
                                                      const Eigen::Vector3d& pelvisOffset,
                                                      CaptureLabelsOutcome& o, JobContext& job) {
  o.humanPoints = points::humanPointsPath(r.sequence);
  if (!r.resegment && fs::is_regular_file(o.humanPoints))
    return points::readHumanPoints(o.humanPoints);
  points::SequenceSegmentationOptions options = r.segmentation;
  if (options.imuOffset.isZero()) options.imuOffset = pelvisOffset;  // trans + J0 = pelvis
  SubJobContext segmentJob(job, 0.1, 0.8);
  const auto result = points::segmentSequence(input.framePaths(), guide, options, segmentJob);
  auto frames = result.asFileFrames();
  job.throwIfCancelled();
  points::writeHumanPoints(o.humanPoints, frames);
  o.segmented = true;
  return frames;
}

}  // namespace

fs::path defaultLabelsPath(const fs::path& sequence) {
  return sequence / (discoverSequence(sequence).name + "_labels.pkl");
}

void readProjectInputs(ProjectStore& store, CaptureLabelsRequest& r) {
  const std::string file = store.file().string();
  r.mocapClock = readProjectClock(store, ClockStream::Imu);
  if (const auto value = store.get(annotation_kinds::kImuToWorld, "R_WI")) {
    const auto stored = calib::parseImuWorldValue(*value);
    if (!stored) throw FormatError(file, "calib.imu_world 'R_WI': not a 3x3 rotation matrix");
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = stored->rotation;
    t.translation() = stored->translation;
    r.imuToWorld = t;
  }
  r.refined = mapping::readRefinedPoses(store);
}

labels::Labels buildCaptureLabels(const CaptureLabelsRequest& r, JobContext& job,
                                  CaptureLabelsOutcome* outcomeOut) {
  r.segmentation.check();
  CaptureLabelsOutcome local;
  CaptureLabelsOutcome& o = outcomeOut ? *outcomeOut : local;
  const SequenceLayout layout = discoverSequence(r.sequence);
  const fs::path npz = r.motionNpz.empty() ? layout.imuNpz : r.motionNpz;
  if (npz.empty())
    throw FormatError(layout.root.string(),
                      "no IMU motion (mocap_data/*.npz): run Capture > Convert BVH to SMPL first");
  job.reportProgress(0.0, "reading the IMU motion");
  const SmplMotion motion = mocap::readSmplMotionNpz(npz);
  const double rate = motion.framerate > 0 ? motion.framerate : 100.0;
  mapping::MapInput input = mapping::openSequenceMapInput(r.sequence);  // frames <-> poses
  const Trajectory given = input.poses;
  o.lidarFrames = input.size();
  if (!input.gaps.empty()) o.notes.push_back(input.gapText + ": those frames have no points");
  if (!r.refined.empty())
    o.refinedFrames = input.useRefinedPoses(mapping::refinedTrajectory(given, r.refined));

  o.synced = r.mocapClock.has_value();
  const sync::PiecewiseClock clock = r.mocapClock ? *r.mocapClock : startsWithLidar(given[0].time);
  if (!o.synced)
    o.notes.push_back(
        "not synchronised: the IMU motion is taken to start with the first LiDAR frame; sync "
        "the IMU and write the labels again");
  o.placed = r.imuToWorld.has_value();
  const Eigen::Isometry3d imuToWorld = r.imuToWorld.value_or(Eigen::Isometry3d::Identity());
  const BodyModel model =
      r.modelNpz.empty() ? makeProceduralBodyModel() : BodyModel::load(r.modelNpz);
  const Eigen::Vector3d pelvis = shapeBody(model, motion.betas).joints.row(0).transpose();  // J0
  if (!o.placed)
    o.notes.push_back("no R_WI in the project: the IMU motion is used in its own frame");

  labels::Labels L;
  const std::size_t n = input.size();
  L.totalFrames = static_cast<std::int64_t>(n);
  if (n > 1 && given.back().time > given.front().time)
    L.framerate = double(n - 1) / (given.back().time - given.front().time);
  auto& fp = L.firstPerson;
  auto& sp = L.secondPerson;
  fp.motion.gender = sp.motion.gender = "male";
  sp.motion.betas = motion.betas;
  points::SegmentationGuide guide;
  guide.imuPosition.resize(n);
  guide.sensorPosition.resize(n);
  std::vector<long> labelIndex(n, -1);  // LiDAR frame -> row in frame_num
  for (std::size_t i = 0; i < n; ++i) {
    guide.sensorPosition[i] = given[i].translation;  // the stored frame's own sensor
    const long row = sync::nearestStreamFrame(clock, given[i].time, rate, long(motion.size()));
    if (row < 0) continue;
    SmplPose pose = motion.poses[std::size_t(row)];
    Eigen::Vector3d trans = motion.trans[std::size_t(row)];
    if (o.placed) place(imuToWorld, pelvis, pose, trans);
    guide.imuPosition[i] = trans;
    labelIndex[i] = long(L.frameNum.size());
    L.frameNum.push_back(std::int64_t(i));
    const TimedPose& p = input.poses[i];
    fp.lidarTraj.push_back({double(p.frameId >= 0 ? p.frameId : int(i)), p.translation.x(),
                            p.translation.y(), p.translation.z(), p.rotation.x(), p.rotation.y(),
                            p.rotation.z(), p.rotation.w(), p.time});
    sp.motion.poses.push_back(pose);
    sp.motion.trans.push_back(trans);
  }
  if (L.frameNum.empty())
    throw FormatError(npz.string(), "the IMU motion (" + std::to_string(motion.size()) +
                                        " frames at " + std::to_string(rate) +
                                        " Hz) covers no LiDAR frame under the IMU clock");
  sp.trans = sp.motion.trans;
  o.labelledFrames = L.frameNum.size();
  job.throwIfCancelled();

  const auto frames = performerPoints(r, input, guide, pelvis, o, job);
  const std::string pointsFile = o.humanPoints.string();
  for (std::size_t k = 0; k < frames.size(); ++k) {
    job.throwIfCancelled();
    job.reportProgress(0.8 + 0.2 * double(k) / double(frames.size()), "performer points");
    const auto& f = frames[k];
    if (f.frameId < 0 || std::size_t(f.frameId) >= n)
      throw FormatError(pointsFile, "frame_id " + std::to_string(f.frameId) +
                                        " is not a LiDAR frame (" + std::to_string(n) + ")");
    const std::size_t i = std::size_t(f.frameId);
    if (!f.valid || labelIndex[i] < 0 || (f.indices.empty() && f.added.empty())) continue;
    const auto cloud = input.worldFrame(i);  // moved onto its refined pose
    if (!cloud)
      throw FormatError(pointsFile, "frame_id " + std::to_string(f.frameId) +
                                        " has points but is a gap of the capture (no PCD file)");
    std::vector<Eigen::Vector3f> pts;
    pts.reserve(f.indices.size() + f.added.size());
    for (const std::uint32_t idx : f.indices) {
      if (idx >= cloud->size())
        throw FormatError(pointsFile, "frame_id " + std::to_string(f.frameId) + ": point index " +
                                          std::to_string(idx) + " outside its " +
                                          std::to_string(cloud->size()) + " points");
      pts.push_back(cloud->xyz[idx]);
    }
    const bool moved = i < input.corrections.size() && input.corrections[i];
    for (const auto& a : f.added)
      pts.push_back(moved ? (input.corrections[i]->cast<float>() * a).eval() : a);
    sp.pointFrame.push_back(f.frameId);
    sp.pointClouds.push_back(std::move(pts));
  }
  o.pointFrames = sp.pointFrame.size();
  job.reportProgress(1.0, "labels ready");
  return L;
}

CaptureLabelsOutcome writeCaptureLabels(const CaptureLabelsRequest& r, JobContext& job) {
  CaptureLabelsOutcome o;
  o.out = r.out.empty() ? defaultLabelsPath(r.sequence) : r.out;
  if (!r.overwrite && fs::exists(o.out)) throw OutputExists(o.out.string());
  const labels::Labels L = buildCaptureLabels(r, job, &o);
  job.throwIfCancelled();
  labels::writeLabels(o.out, L);
  return o;
}

}  // namespace s4d::pipeline
