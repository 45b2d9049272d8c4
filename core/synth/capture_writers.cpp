// Label pickle, dataset_params.json, IMU files and ground_truth/ of a synthetic capture.

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "core/base/file_util.h"
#include "core/body/lbs.h"
#include "core/formats/bvh.h"
#include "core/labels/labels.h"
#include "core/npz/npz.h"
#include "core/synth/capture_record.h"
#include "core/synth/generator.h"

namespace s4d::synth {
namespace fs = std::filesystem;
namespace {
std::vector<double> flatPoses(const std::vector<TrueBodyFrame>& f) {
  std::vector<double> out;
  out.reserve(f.size() * 72);
  for (const auto& x : f) out.insert(out.end(), x.pose.begin(), x.pose.end());
  return out;
}
std::vector<double> flatTrans(const std::vector<TrueBodyFrame>& f) {
  std::vector<double> out;
  for (const auto& x : f) out.insert(out.end(), {x.trans.x(), x.trans.y(), x.trans.z()});
  return out;
}
Eigen::Isometry3d worldToLidar(const TimedPose& p) {
  return p.isometry().inverse();
}

// IMU samples resampled to the LiDAR frames (nearest sample, as the public tools do).
std::vector<TrueBodyFrame> imuAtLidar(const CaptureRecord& r) {
  std::vector<TrueBodyFrame> out(r.lidarCaptureTimes.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const std::size_t k = nearestImuSample(r.imu, r.imuModel, r.lidarCaptureTimes[i]);
    out[i].pose = r.imu.poses[k];
    out[i].trans = r.imu.pelvis[k] - r.restPelvis;
  }
  return out;
}

int nearestVideoFrame(const CaptureRecord& r, double tCapture) {
  const double tv = (tCapture - r.options.videoOffset) / (1 + r.options.videoDrift);
  return static_cast<int>(std::lround(tv * r.options.fps));
}

nlohmann::json rgbInfoJson(const CaptureRecord& r) {
  const CameraIntrinsics& k = r.rig.intrinsics;
  nlohmann::json j;
  j["width"] = k.width;
  j["height"] = k.height;
  j["fps"] = k.fps;
  j["intrinsics"] = {k.fx, k.fy, k.cx, k.cy};
  j["dist"] = {k.dist[0], k.dist[1], k.dist[2], k.dist[3], k.dist[4]};
  const Eigen::Matrix4d m = r.rig.lidarToCamera.matrix();
  j["lidar2cam"] = nlohmann::json::array();
  for (int a = 0; a < 4; ++a) j["lidar2cam"].push_back({m(a, 0), m(a, 1), m(a, 2), m(a, 3)});
  return j;
}

void writeJson(const fs::path& path, const nlohmann::json& j) {
  writeFileAtomic(path, j.dump(2) + "\n");
}

}  // namespace

void writeLabelsPickle(const fs::path& path, const CaptureRecord& r) {
  const auto n = static_cast<std::int64_t>(r.lidarCaptureTimes.size());
  labels::Labels L;
  for (std::int64_t i = 0; i < n; ++i) L.frameNum.push_back(i);
  L.framerate = r.options.lidarRate;
  L.totalFrames = n;

  labels::FirstPerson& fp = L.firstPerson;
  for (const auto& p : r.lidarTrajectory)
    fp.lidarTraj.push_back({double(p.frameId), p.translation.x(), p.translation.y(),
                            p.translation.z(), p.rotation.x(), p.rotation.y(), p.rotation.z(),
                            p.rotation.w(), p.time});
  auto fill = [&](SmplMotion& m, const std::vector<TrueBodyFrame>& frames,
                  const std::array<double, 10>& betas) {
    for (const auto& f : frames) {
      m.poses.push_back(f.pose);
      m.trans.push_back(f.trans);
    }
    m.betas = betas;
    m.gender = "male";
    m.framerate = r.options.lidarRate;
  };
  fill(fp.motion, r.scanner, r.scannerBetas);

  // Before optimization: the IMU's view (no opt_pose).
  labels::SecondPerson& sp = L.secondPerson;
  const std::vector<TrueBodyFrame> imu = imuAtLidar(r);
  fill(sp.motion, imu, r.betas);
  sp.trans = sp.motion.trans;
  for (std::int64_t i = 0; i < n; ++i) {
    if (r.humanPoints[i].empty()) continue;
    sp.pointClouds.push_back(r.humanPoints[i]);
    sp.pointFrame.push_back(i);
  }

  labels::RgbInfo info;
  info.camera = r.rig.intrinsics;
  info.lidarToCamera = r.rig.lidarToCamera.matrix();
  L.rgbInfo = info;

  // Per LiDAR frame: the nearest video frame and the performer's detection in it.
  std::map<int, const SimulatedDetection*> performerDet;
  for (const auto& d : r.detections)
    if (d.truth == "performer") performerDet[d.detection.frame] = &d;
  labels::RgbFrames frames;
  for (std::int64_t i = 0; i < n; ++i) {
    const int nearest = nearestVideoFrame(r, r.lidarCaptureTimes[i]);
    const int j = std::clamp(nearest, 0, r.videoFrames - 1);
    frames.fileBasename.push_back(videoFrameBasename(r.videoTime(j)));
    frames.lidarTstamps.push_back(r.lidarTrajectory[i].time);
    const auto it = performerDet.find(j);
    if (nearest == j && it != performerDet.end()) {
      const Detection& d = it->second->detection;
      frames.bbox.push_back(d.box);
      if (d.hasKeypoints)
        frames.skel2d.push_back(d.keypoints);
      else
        frames.skel2d.push_back(std::nullopt);
    } else {
      frames.bbox.push_back(std::nullopt);
      frames.skel2d.push_back(std::nullopt);
    }
    const Eigen::Isometry3d cam = r.rig.lidarToCamera * worldToLidar(r.lidarTrajectory[i]);
    frames.camPose.push_back(cam.matrix());
  }
  L.rgbFrames = std::move(frames);
  labels::writeLabels(path, L);
}

void writeDatasetParams(const fs::path& path, const CaptureRecord& r) {
  nlohmann::json j;
  std::vector<double> lidarSync, mocapSync, rgbSync;
  for (const double t : r.jumpApex) {
    lidarSync.push_back(r.lidarTime(t));
    mocapSync.push_back((t - r.options.imuOffset) / (1 + r.options.imuDrift));
    rgbSync.push_back((t - r.options.videoOffset) / (1 + r.options.videoDrift));
  }
  j["lidar_sync"] = lidarSync;
  j["mocap_sync"] = mocapSync;
  j["rgb_sync"] = rgbSync;
  j["lidar_framerate"] = r.options.lidarRate;
  j["mocap_framerate"] = r.options.imuRate;
  const int n = static_cast<int>(r.lidarCaptureTimes.size());
  const double firstKey = r.jumpApex.empty() ? 0.0 : r.jumpApex.front();
  j["start"] = std::max(0, static_cast<int>(std::floor((firstKey - 2.0) * r.options.lidarRate)));
  j["end"] = n - 1;
  j["gap_frame"] = nlohmann::json::array();
  j["first_person"] = {{"betas", r.scannerBetas}, {"gender", "male"}};
  j["second_person"] = {{"betas", r.betas}, {"gender", "male"}};
  j["RGB_info"] = rgbInfoJson(r);
  writeJson(path, j);
}

void writeImuFiles(const fs::path& dir, const CaptureRecord& r, const BodyModel& model) {
  const std::string seq = r.options.sequenceName;
  const std::size_t m = r.imu.times.size();
  std::vector<double> poses, trans;
  poses.reserve(m * 72);
  for (std::size_t k = 0; k < m; ++k) {
    poses.insert(poses.end(), r.imu.poses[k].begin(), r.imu.poses[k].end());
    const Eigen::Vector3d t = r.imu.pelvis[k] - r.restPelvis;
    trans.insert(trans.end(), {t.x(), t.y(), t.z()});
  }
  NpzWriter npz(dir / "mocap_data" / (seq + "_second.npz"));
  npz.add("poses", NpyArray::fromValues<double>({m, 72}, poses));
  npz.add("trans", NpyArray::fromValues<double>({m, 3}, trans));
  const std::vector<double> betas(r.betas.begin(), r.betas.end());
  npz.add("betas", NpyArray::fromValues<double>({10}, betas));
  npz.add("mocap_framerate",
          NpyArray::fromValues<double>({}, std::vector<double>{r.imuModel.rate}));
  npz.close();

  // BVH: the SMPL skeleton in the suit's Y-up frame, centimetres, root position + YXZ angles.
  static const char* kNames[24] = {
      "Hips",        "LeftUpLeg",    "RightUpLeg",    "Spine",     "LeftLeg",     "RightLeg",
      "Spine1",      "LeftFoot",     "RightFoot",     "Spine2",    "LeftToeBase", "RightToeBase",
      "Neck",        "LeftShoulder", "RightShoulder", "Head",      "LeftArm",     "RightArm",
      "LeftForeArm", "RightForeArm", "LeftHand",      "RightHand", "LeftHandEnd", "RightHandEnd"};
  const ShapedBody shaped = shapeBody(model, r.betas);
  const auto& parents = model.parents();
  BvhMotion bvh;
  using C = BvhChannel;
  std::array<int, 24> index{};
  for (int j = 0; j < 24; ++j) {
    const Eigen::Vector3d off =
        j == 0 ? Eigen::Vector3d::Zero()
               : Eigen::Vector3d(
                     (shaped.joints.row(j) - shaped.joints.row(parents[j])).transpose() * 100.0);
    std::vector<C> ch = {C::Yrotation, C::Xrotation, C::Zrotation};
    if (j == 0)
      ch = {C::Xposition, C::Yposition, C::Zposition, C::Yrotation, C::Xrotation, C::Zrotation};
    index[j] = bvh.addJoint(kNames[j], j == 0 ? -1 : index[parents[j]], off, ch);
    if (j == 10 || j == 11 || j == 15 || j == 22 || j == 23)
      bvh.addEndSite(index[j],
                     Eigen::Vector3d(0, j == 15 ? 10.0 : 0.0, j == 10 || j == 11 ? 5.0 : 0.0));
  }
  bvh.frameTime = 1.0 / r.imuModel.rate;
  bvh.resizeFrames(static_cast<int>(m));
  const Eigen::Matrix3d zUpToYUp =
      Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  for (std::size_t k = 0; k < m; ++k) {
    double* row = bvh.frame(static_cast<int>(k));
    const Eigen::Vector3d p = zUpToYUp * r.imu.pelvis[k] * 100.0;
    row[0] = p.x();
    row[1] = p.y();
    row[2] = p.z();
    for (int j = 0; j < 24; ++j) {
      const Eigen::Vector3d aa(r.imu.poses[k][3 * j], r.imu.poses[k][3 * j + 1],
                               r.imu.poses[k][3 * j + 2]);
      Eigen::Matrix3d R = rodrigues(aa);
      if (j == 0) R = zUpToYUp * R;
      setBvhLocalRotation(bvh.joints[index[j]], Eigen::Quaterniond(R), row);
    }
  }
  writeBvh(dir / "mocap_data" / (seq + "_second.bvh"), bvh);
}

void writeGroundTruth(const fs::path& dir, const CaptureRecord& r) {
  const auto n = static_cast<std::uint64_t>(r.lidarCaptureTimes.size());
  {
    std::vector<double> joints, times;
    for (std::uint64_t i = 0; i < n; ++i) {
      for (const auto& j : r.truthJoints[i]) joints.insert(joints.end(), {j.x(), j.y(), j.z()});
      times.push_back(r.lidarTrajectory[i].time);
    }
    NpzWriter npz(dir / "smpl_gt.npz");
    npz.add("poses", NpyArray::fromValues<double>({n, 72}, flatPoses(r.truth)));
    npz.add("trans", NpyArray::fromValues<double>({n, 3}, flatTrans(r.truth)));
    npz.add("joints", NpyArray::fromValues<double>({n, 24, 3}, joints));
    npz.add("lidar_tstamps", NpyArray::fromValues<double>({n}, times));
    const std::vector<double> betas(r.betas.begin(), r.betas.end());
    npz.add("betas", NpyArray::fromValues<double>({10}, betas));
    npz.add("rest_pelvis",
            NpyArray::fromValues<double>(
                {3}, std::vector<double>{r.restPelvis.x(), r.restPelvis.y(), r.restPelvis.z()}));
    npz.close();
  }
  {
    const auto m = static_cast<std::uint64_t>(r.videoFrames);
    std::vector<double> cams, joints, boxes, kps;
    for (std::uint64_t j = 0; j < m; ++j) {
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) cams.push_back(r.videoCamPose[j](a, b));
      for (const auto& q : r.videoJoints[j]) joints.insert(joints.end(), {q.x(), q.y(), q.z()});
      const PersonView& v = r.videoPerformer[j];
      const double nan = std::nan("");
      if (v.visible)
        boxes.insert(boxes.end(), {v.box.x1, v.box.y1, v.box.x2, v.box.y2});
      else
        boxes.insert(boxes.end(), {nan, nan, nan, nan});
      for (const auto& k : v.keypoints)
        kps.insert(kps.end(), {v.visible ? k.x : nan, v.visible ? k.y : nan, k.confidence});
    }
    NpzWriter npz(dir / "video_truth.npz");
    npz.add("cam_pose", NpyArray::fromValues<double>({m, 4, 4}, cams));
    npz.add("joints", NpyArray::fromValues<double>({m, 24, 3}, joints));
    npz.add("boxes", NpyArray::fromValues<double>({m, 4}, boxes));
    npz.add("keypoints", NpyArray::fromValues<double>({m, 17, 3}, kps));
    npz.close();
  }
  {
    nlohmann::json s;
    s["convention"] = "t_lidar = (1 + drift) * t_stream + offset (LiDAR clock of the PCD names)";
    s["lidar_start"] = r.lidarStart;
    s["video"] = {{"offset", r.lidarStart + r.options.videoOffset},
                  {"drift", r.options.videoDrift}};
    s["imu"] = {{"offset", r.lidarStart + r.options.imuOffset}, {"drift", r.options.imuDrift}};
    std::vector<double> lidar, video, imu;
    for (const double t : r.jumpApex) {
      lidar.push_back(r.lidarTime(t));
      video.push_back((t - r.options.videoOffset) / (1 + r.options.videoDrift));
      imu.push_back((t - r.options.imuOffset) / (1 + r.options.imuDrift));
    }
    s["jump_apex"] = {{"lidar", lidar}, {"video", video}, {"imu", imu}};
    writeJson(dir / "sync.json", s);
  }
  {
    nlohmann::json c;
    c["RGB_info"] = rgbInfoJson(r);
    const Eigen::Matrix4d h = r.rig.headToSensor.matrix();
    c["head_to_lidar"] = nlohmann::json::array();
    for (int a = 0; a < 4; ++a) c["head_to_lidar"].push_back({h(a, 0), h(a, 1), h(a, 2), h(a, 3)});
    c["lidar_tilt_deg"] = r.rig.tiltDeg;
    c["lidar_mount_yaw_deg"] = r.rig.mountYawDeg;
    c["imu_heading_drift_deg_per_min"] = r.options.imuHeadingDriftDegPerMin;
    writeJson(dir / "calibration.json", c);
  }
  {
    nlohmann::json h = nlohmann::json::array();
    for (std::uint64_t i = 0; i < n; ++i)
      h.push_back(
          {{"frame_id", i}, {"pcd", r.pcdStems[i] + ".pcd"}, {"indices", r.humanIndices[i]}});
    writeFileAtomic(dir / "human_points.json", h.dump() + "\n");
  }
  {
    nlohmann::json t = nlohmann::json::array();
    for (const auto& d : r.detections)
      t.push_back(
          {{"frame", d.detection.frame}, {"track_id", d.detection.trackId}, {"truth", d.truth}});
    writeFileAtomic(dir / "tracks.json", t.dump() + "\n");
  }
  {
    std::string seg;
    for (const auto& line : r.segmentLog) seg += line + "\n";
    writeFileAtomic(dir / "segments.txt", seg);
  }
  const std::string readme = R"(# Ground truth of a synthetic SLOPER4D capture

Written by the SLOPER4D Studio synthetic generator (core/synth). World is Z-up, metres.
The LiDAR clock is the one of the PCD file names and lidar_trajectory.txt.

- smpl_gt.npz: the performer's true SMPL parameters per LiDAR frame: poses (N,72) axis-angle
  (global orientation in world coordinates), trans (N,3) (SMPL convention: the orientation
  turns about rest_pelvis = J0(betas)), joints (N,24,3) world joint positions, lidar_tstamps (N,),
  betas (10,). The label pickle's second_person pose/mocap_trans are the IMU's (drifting) view.
- sync.json: per stream (video, imu) the clock model t_lidar = (1 + drift) * t_stream + offset;
  video time of frame j is j / fps, IMU time of sample k is k / mocap_framerate. jump_apex: the
  true apex time of each jump on each clock.
- calibration.json: RGB_info (intrinsics [fx, fy, cx, cy], OpenCV dist [k1, k2, p1, p2, k3],
  lidar2cam 4x4 mapping LiDAR to OpenCV camera coordinates), head_to_lidar, LiDAR tilt.
- human_points.json: per LiDAR frame, indices (0-based, into the points of that PCD file) of
  the returns that hit the performer's mesh (range noise included).
- video_truth.npz: per video frame j (video time j / fps): cam_pose (M,4,4) world -> camera,
  joints (M,24,3) the performer's true joints, boxes (M,4) the true box [x1, y1, x2, y2] of the
  projected mesh clipped to the image (NaN when not visible), keypoints (M,17,3) true COCO-17
  (x, y, v with v = 2 inside the image, 0 outside).
- tracks.json: per detection (file order of the MOT and COCO files) its frame (0-based),
  track_id and the truth: "performer", "passerby_K" or "false_positive".
- scene_mesh.ply: the scene's surfaces as triangles with colours.
- segments.txt: the performer's script: start, end (seconds since the first LiDAR frame), activity.

Sensor streams outside ground_truth/ (what a user's capture would hold):
- <seq>_labels.pkl: as the public tools write it before optimization: second_person pose and
  mocap_trans are the IMU suit's (drifting heading and translation, noisy joints), resampled to
  the LiDAR frames by nearest sample; point_clouds are the true performer returns; first_person
  is the scanning person in a standing posture under the helmet; bbox / skel_2d come from the
  simulated detector (the performer's detection of the nearest video frame, [] when missed).
- mocap_data/<seq>_second.npz (poses (M,72), trans (M,3), betas, mocap_framerate) and
  mocap_data/<seq>_second.bvh (SMPL skeleton, Y-up, centimetres): the IMU stream at its own rate
  and clock, world-aligned but drifting.
- <seq>_detections_coco.json (COCO results) and <seq>_tracks_mot.txt (MOTChallenge): detector
  plus tracker output with noise, misses, false positives, passers-by and identity switches.
Passers-by are drawn in the video and detected, but not in the LiDAR frames.
)";
  writeFileAtomic(dir / "README.md", readme);
}

}  // namespace s4d::synth
