#include "core/synth/generator.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <thread>

#include "core/base/log.h"
#include "core/body/procedural_body.h"
#include "core/formats/coco_json.h"
#include "core/formats/mot_text.h"
#include "core/formats/trajectory_io.h"
#include "core/pointcloud/pcd.h"
#include "core/pointcloud/ply.h"
#include "core/synth/capture_record.h"
#include "core/synth/lidar_sim.h"
#include "core/synth/renderer.h"
#include "core/video/video_writer.h"

namespace s4d::synth {
namespace fs = std::filesystem;
namespace {

constexpr double kLidarStart = 1634710215.0;  // like the Unix times of the public frames

int threadCount(const SynthOptions& o) {
  if (o.threads > 0) return o.threads;
  return std::max(1u, std::thread::hardware_concurrency());
}

// Runs work(i) for i in [0, n) on `threads` threads; the first exception is rethrown.
template <typename F>
void parallelFor(int n, int threads, const JobContext& job, F&& work) {
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex m;
  auto run = [&] {
    try {
      for (int i = next++; i < n; i = next++) {
        if (job.isCancelled()) return;
        work(i);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(m);
      if (!error) error = std::current_exception();
      next = n;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::min(threads, n); ++t) pool.emplace_back(run);
  run();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  job.throwIfCancelled();
}

std::uint32_t partColor(int joint) {
  switch (joint) {
    case 12:
    case 15:
    case 20:
    case 21:
    case 22:
    case 23:
      return 0xd9a384;  // skin
    case 7:
    case 8:
    case 10:
    case 11:
      return 0x2b2b2b;  // shoes
    case 0:
    case 1:
    case 2:
    case 4:
    case 5:
      return 0x2f4a7a;  // trousers
    default:
      return 0xc0392b;  // shirt
  }
}

FaceColoredMesh performerMesh(const BodyModel& model, const BodyFrame& b,
                              const std::vector<std::uint32_t>& faceColors) {
  FaceColoredMesh m;
  m.vertices.resize(b.vertices.rows());
  for (Eigen::Index v = 0; v < b.vertices.rows(); ++v)
    m.vertices[v] = b.vertices.row(v).transpose().cast<float>();
  m.faces.resize(model.faceCount());
  for (int f = 0; f < model.faceCount(); ++f)
    for (int c = 0; c < 3; ++c) m.faces[f][c] = static_cast<std::uint32_t>(model.faces()(f, c));
  m.faceColors = faceColors;
  return m;
}

// SMPL joints -> COCO-17; the face points are placed from the head joint's orientation.
PersonView performerView(const BodyFrame& b, const CameraIntrinsics& k,
                         const Eigen::Isometry3d& worldToCam) {
  PersonView v;
  Box2d box{1e18, 1e18, -1e18, -1e18};
  int inFront = 0;
  for (Eigen::Index i = 0; i < b.vertices.rows(); ++i) {
    const auto p = projectWorldPoint(k, worldToCam, b.vertices.row(i).transpose());
    if (!p) continue;
    ++inFront;
    box.x1 = std::min(box.x1, p->x());
    box.y1 = std::min(box.y1, p->y());
    box.x2 = std::max(box.x2, p->x());
    box.y2 = std::max(box.y2, p->y());
  }
  // Only a body wholly in front of the camera gives a meaningful box.
  if (inFront < b.vertices.rows()) return v;
  if (box.x2 < 0 || box.y2 < 0 || box.x1 > k.width - 1 || box.y1 > k.height - 1) return v;
  box.x1 = std::clamp(box.x1, 0.0, k.width - 1.0);
  box.x2 = std::clamp(box.x2, 0.0, k.width - 1.0);
  box.y1 = std::clamp(box.y1, 0.0, k.height - 1.0);
  box.y2 = std::clamp(box.y2, 0.0, k.height - 1.0);
  v.visible = box.area() > 0;
  v.box = box;
  const Eigen::Matrix3d& R = b.transforms.rotation[15];
  const Eigen::Vector3d head = b.joints.row(15).transpose();
  const Eigen::Vector3d fwd = R * Eigen::Vector3d::UnitZ(), up = R * Eigen::Vector3d::UnitY(),
                        left = R * Eigen::Vector3d::UnitX();
  std::array<Eigen::Vector3d, 17> pts;
  pts[0] = head + 0.10 * fwd + 0.01 * up;
  pts[1] = head + 0.08 * fwd + 0.035 * left + 0.04 * up;
  pts[2] = head + 0.08 * fwd - 0.035 * left + 0.04 * up;
  pts[3] = head + 0.075 * left + 0.02 * up;
  pts[4] = head - 0.075 * left + 0.02 * up;
  const int smpl[12] = {16, 17, 18, 19, 20, 21, 1, 2, 4, 5, 7, 8};
  for (int j = 0; j < 12; ++j) pts[5 + j] = b.joints.row(smpl[j]).transpose();
  v.hasKeypoints = true;
  for (int j = 0; j < 17; ++j) {
    const auto p = projectWorldPoint(k, worldToCam, pts[j]);
    if (!p) continue;
    v.keypoints[j].x = p->x();
    v.keypoints[j].y = p->y();
    const bool inside = p->x() >= 0 && p->y() >= 0 && p->x() < k.width && p->y() < k.height;
    v.keypoints[j].confidence = inside ? 2 : 0;
  }
  return v;
}

PersonView boxView(const Eigen::Vector3d& c, const Eigen::Vector3d& h, const CameraIntrinsics& k,
                   const Eigen::Isometry3d& worldToCam) {
  PersonView v;
  Box2d box{1e18, 1e18, -1e18, -1e18};
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d p =
        c + Eigen::Vector3d((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                            (i & 4) ? h.z() : -h.z());
    const auto q = projectWorldPoint(k, worldToCam, p);
    if (!q) return v;
    box.x1 = std::min(box.x1, q->x());
    box.y1 = std::min(box.y1, q->y());
    box.x2 = std::max(box.x2, q->x());
    box.y2 = std::max(box.y2, q->y());
  }
  if (box.x2 < 0 || box.y2 < 0 || box.x1 > k.width - 1 || box.y1 > k.height - 1) return v;
  box.x1 = std::clamp(box.x1, 0.0, k.width - 1.0);
  box.x2 = std::clamp(box.x2, 0.0, k.width - 1.0);
  box.y1 = std::clamp(box.y1, 0.0, k.height - 1.0);
  box.y2 = std::clamp(box.y2, 0.0, k.height - 1.0);
  v.visible = box.area() > 0;
  v.box = box;
  return v;
}

std::array<double, 10> betasFor(std::uint64_t seed, std::uint64_t who) {
  Rng rng(seed, kRngMotion, who);
  std::array<double, 10> b{};
  for (double& x : b) x = std::clamp(rng.normal(0.5), -1.5, 1.5);
  return b;
}

std::uint64_t folderBytes(const fs::path& dir) {
  std::uint64_t total = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) total += e.file_size();
  return total;
}

}  // namespace

std::string lidarFrameStem(double t) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f", t);
  std::string s(buf);
  std::replace(s.begin(), s.end(), '.', '_');
  return s;
}

std::string videoFrameBasename(double t) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f.jpg", t);
  return buf;
}

SynthSummary generateCapture(const SynthOptions& options, const fs::path& outDir, JobContext& job) {
  options.check();
  const int threads = threadCount(options);
  job.reportProgress(0.0, "building the scene and the performer");
  const fs::path lidarDir = outDir / "lidar_data", framesDir = lidarDir / "lidar_frames_rot";
  const fs::path gtDir = outDir / "ground_truth";
  for (const auto& d : {framesDir, outDir / "rgb_data", outDir / "mocap_data", gtDir})
    fs::create_directories(d);
  const std::string seq = options.sequenceName;

  const BodyModel model =
      options.modelNpz.empty() ? makeProceduralBodyModel() : BodyModel::load(options.modelNpz);
  const Scene scene = buildDefaultScene();
  const PerformerScript script = PerformerScript::build(options.seconds);
  CaptureRecord rec;
  rec.options = options;
  rec.lidarStart = kLidarStart;
  rec.betas = betasFor(options.seed, 1);
  rec.scannerBetas = betasFor(options.seed, 2);
  rec.rig = makeRig(options.videoWidth, options.videoHeight, options.fps, options.lidarTiltDeg);
  rec.jumpApex = script.jumpApexTimes();
  for (const auto& s : script.segments()) {
    char line[128];
    std::snprintf(line, sizeof line, "%.3f %.3f %s", s.t0, s.t1, activityName(s.activity));
    rec.segmentLog.push_back(line);
  }
  const PerformerBody body(model, rec.betas, script, scene, threads);
  rec.restPelvis = body.restPelvis();
  const ScannerPath scanner = ScannerPath::build(script, scene, options.seconds, options.seed);
  job.throwIfCancelled();

  // --- Scene files.
  const FaceColoredMesh sceneMesh = scene.triangulate(1.0);
  {
    TriangleMesh m;  // per-vertex colours for the PLY: each face gets its own corners
    for (std::size_t f = 0; f < sceneMesh.faces.size(); ++f) {
      const auto base = static_cast<std::uint32_t>(m.vertices.size());
      for (int c = 0; c < 3; ++c) {
        m.vertices.push_back(sceneMesh.vertices[sceneMesh.faces[f][c]]);
        m.colors.push_back(sceneMesh.faceColors[f]);
      }
      m.faces.push_back({base, base + 1, base + 2});
    }
    writePly(gtDir / "scene_mesh.ply", m);
  }

  // --- LiDAR frames.
  const int nLidar = static_cast<int>(std::floor(options.seconds * options.lidarRate + 1e-9));
  LidarModel lidar;
  lidar.beams = options.lidarBeams;
  lidar.columns = options.lidarColumns;
  lidar.verticalFovDeg = options.lidarVerticalFovDeg;
  lidar.maxRange = options.lidarMaxRange;
  lidar.rangeNoise = options.rangeNoise;
  lidar.dropoutRate = options.dropoutRate;
  lidar.strayRate = options.strayRate;
  rec.lidarCaptureTimes.resize(nLidar);
  rec.lidarTrajectory.resize(nLidar);
  rec.pcdStems.resize(nLidar);
  rec.truth.resize(nLidar);
  rec.scanner.resize(nLidar);
  rec.humanIndices.resize(nLidar);
  rec.humanPoints.resize(nLidar);
  rec.truthJoints.resize(nLidar);
  std::vector<std::uint64_t> pointCounts(nLidar, 0);
  std::atomic<int> lidarDone{0};
  std::mutex progressMutex;
  std::vector<std::array<std::uint32_t, 3>> bodyFaces(model.faceCount());
  for (int f = 0; f < model.faceCount(); ++f)
    for (int c = 0; c < 3; ++c) bodyFaces[f][c] = static_cast<std::uint32_t>(model.faces()(f, c));
  constexpr int kChunk = 32;  // frames whose meshes are skinned together
  for (int first = 0; first < nLidar; first += kChunk) {
    const int count = std::min(kChunk, nLidar - first);
    std::vector<double> chunkTimes(count);
    for (int k = 0; k < count; ++k) chunkTimes[k] = (first + k) / options.lidarRate;
    const std::vector<VertexMatrix> chunkVerts = body.evaluateVertices(chunkTimes, threads);
    parallelFor(count, threads, job, [&](int k) {
      const int i = first + k;
      const double t = chunkTimes[k];
      const BodyFrame b = body.evaluate(t, false);
      const VertexMatrix& bv = chunkVerts[k];
      std::vector<Eigen::Vector3f> verts(bv.rows());
      for (Eigen::Index v = 0; v < bv.rows(); ++v) verts[v] = bv.row(v).transpose().cast<float>();
      const TriangleBvh bvh(verts, bodyFaces);
      const Eigen::Isometry3d pose = scanner.sensorPose(t, rec.rig);
      Rng rng(options.seed, kRngLidar, static_cast<std::uint64_t>(i));
      LidarFrame frame = simulateLidarFrame(lidar, scene, bvh, pose, kLidarStart + t,
                                            1.0 / options.lidarRate, rng);
      rec.pcdStems[i] = lidarFrameStem(kLidarStart + t);
      writePcd(framesDir / (rec.pcdStems[i] + ".pcd"), frame.cloud);
      rec.lidarCaptureTimes[i] = t;
      TimedPose& tp = rec.lidarTrajectory[i];
      tp.time = kLidarStart + t;
      tp.translation = pose.translation();
      tp.rotation = Eigen::Quaterniond(pose.linear()).normalized();
      tp.frameId = i;
      rec.truth[i] = body.at(t);
      for (int j = 0; j < 24; ++j) rec.truthJoints[i][j] = b.joints.row(j).transpose();
      // The scanning person: standing posture under the helmet, facing where the head looks.
      const Eigen::Isometry3d head = scanner.headPose(t);
      const double yaw = std::atan2(head.linear()(1, 0), head.linear()(0, 0));
      const Eigen::Vector3d root = rootAxisAngle(yaw, 0.0);
      TrueBodyFrame& sp = rec.scanner[i];
      for (int c = 0; c < 3; ++c) sp.pose[c] = root[c];
      sp.trans = head.translation() - Eigen::Vector3d(0, 0, 0.72) - body.restPelvis();
      rec.humanIndices[i] = frame.humanIndices;
      for (const auto idx : frame.humanIndices) rec.humanPoints[i].push_back(frame.cloud.xyz[idx]);
      pointCounts[i] = frame.cloud.size();
      const int done = ++lidarDone;
      std::lock_guard<std::mutex> lock(progressMutex);
      job.reportProgress(0.02 + 0.43 * done / nLidar, "casting LiDAR frames");
    });
  }
  writeSloperTrajectory(lidarDir / "lidar_trajectory.txt", rec.lidarTrajectory);

  // Dense scene map: points sampled on the surfaces (hidden faces removed).
  {
    Rng rng(options.seed, kRngSceneMap, 0);
    PointCloud map;
    constexpr double kDensity = 60.0;  // points per square metre
    for (std::size_t f = 0; f < sceneMesh.faces.size(); ++f) {
      const Eigen::Vector3d a = sceneMesh.vertices[sceneMesh.faces[f][0]].cast<double>();
      const Eigen::Vector3d e1 = sceneMesh.vertices[sceneMesh.faces[f][1]].cast<double>() - a;
      const Eigen::Vector3d e2 = sceneMesh.vertices[sceneMesh.faces[f][2]].cast<double>() - a;
      const double area = 0.5 * e1.cross(e2).norm();
      const double expect = area * kDensity;
      int n = static_cast<int>(expect);
      if (rng.uniform() < expect - n) ++n;
      for (int s = 0; s < n; ++s) {
        double u = rng.uniform(), v = rng.uniform();
        if (u + v > 1) {
          u = 1 - u;
          v = 1 - v;
        }
        const Eigen::Vector3d p = a + u * e1 + v * e2;
        if (scene.inside(p, -1, 0.01)) continue;
        map.xyz.push_back(p.cast<float>());
        map.rgb.push_back(sceneMesh.faceColors[f]);
      }
    }
    writePly(lidarDir / (seq + "_" + std::to_string(nLidar) + "frames.ply"), map);
  }
  job.throwIfCancelled();

  // --- Video and detections.
  const double tEndVideo = (options.seconds - options.videoOffset) / (1 + options.videoDrift);
  const int nVideo = std::max(1, static_cast<int>(std::floor(tEndVideo * options.fps)) + 1);
  rec.videoFrames = nVideo;
  const auto map = std::make_shared<const DistortionMap>(rec.rig.intrinsics);
  VideoWriterOptions vw;
  vw.width = options.videoWidth;
  vw.height = options.videoHeight;
  vw.fpsNum = static_cast<int>(std::lround(options.fps * 1000));
  vw.fpsDen = 1000;
  vw.preset = "veryfast";
  vw.crf = 23;
  vw.gopSize = static_cast<int>(std::lround(options.fps));
  VideoWriter writer(outDir / "rgb_data" / (seq + ".MP4"), vw);
  std::vector<std::uint32_t> faceColors(model.faceCount());
  {
    const auto& off = model.skinOffsets();
    const auto& ent = model.skinEntries();
    for (int f = 0; f < model.faceCount(); ++f) {
      const int v = model.faces()(f, 0);
      int best = 0;
      double w = -1;
      for (int e = off[v]; e < off[v + 1]; ++e)
        if (ent[e].weight > w) {
          w = ent[e].weight;
          best = ent[e].index;
        }
      faceColors[f] = partColor(best);
    }
  }
  DetectionNoise dn;
  dn.boxNoise = options.boxNoise;
  dn.keypointNoise = options.keypointNoise;
  dn.missRate = options.missRate;
  dn.falsePositiveRate = options.falsePositiveRate;
  dn.imageWidth = options.videoWidth;
  dn.imageHeight = options.videoHeight;
  DetectionSimulator detector(dn, options.seed);
  const int batch = std::max(16, threads * 4);
  std::vector<Renderer> renderers;
  for (int t = 0; t < threads; ++t) renderers.emplace_back(map);
  rec.videoCamPose.resize(nVideo);
  rec.videoJoints.resize(nVideo);
  rec.videoPerformer.resize(nVideo);
  std::vector<ImageRgb8> images(batch);
  std::vector<std::vector<PersonView>> views(batch);
  for (int first = 0; first < nVideo; first += batch) {
    const int count = std::min(batch, nVideo - first);
    std::vector<double> batchTimes(count);
    for (int k = 0; k < count; ++k) batchTimes[k] = rec.videoCaptureTime(first + k);
    std::vector<VertexMatrix> batchVerts = body.evaluateVertices(batchTimes, threads);
    std::atomic<int> nextSlot{0};
    std::vector<std::thread> pool;
    std::exception_ptr error;
    std::mutex m;
    auto run = [&](int worker) {
      try {
        for (int s = nextSlot++; s < count; s = nextSlot++) {
          const int j = first + s;
          const double t = batchTimes[s];
          BodyFrame b = body.evaluate(t, false);
          b.vertices = std::move(batchVerts[s]);
          const Eigen::Isometry3d w2c = scanner.worldToCamera(t, rec.rig);
          Renderer& r = renderers[worker];
          r.begin(w2c);
          r.draw(sceneMesh);
          r.draw(performerMesh(model, b, faceColors));
          Scene walkers;
          views[s].clear();
          views[s].push_back(performerView(b, rec.rig.intrinsics, w2c));
          rec.videoCamPose[j] = w2c.matrix();
          for (int q = 0; q < 24; ++q) rec.videoJoints[j][q] = b.joints.row(q).transpose();
          rec.videoPerformer[j] = views[s][0];
          for (int k = 0; k < options.passersBy; ++k) {
            OrientedBox box;
            passerByBox(k, t, options.seed, box.center, box.halfExtent);
            box.color = k % 2 ? 0x4c7a4c : 0x7a5c8c;
            walkers.boxes.push_back(box);
            views[s].push_back(boxView(box.center, box.halfExtent, rec.rig.intrinsics, w2c));
          }
          r.draw(walkers.triangulate(0.5));
          r.finish(images[s]);
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(m);
        if (!error) error = std::current_exception();
      }
    };
    for (int t = 1; t < std::min(threads, count); ++t) pool.emplace_back(run, t);
    run(0);
    for (auto& th : pool) th.join();
    if (error) std::rethrow_exception(error);
    for (int s = 0; s < count; ++s) {
      writer.write(images[s]);
      for (auto& d : detector.frame(first + s, views[s])) rec.detections.push_back(std::move(d));
    }
    job.reportProgress(0.45 + 0.4 * (first + count) / nVideo, "rendering and encoding video");
    job.throwIfCancelled();
  }
  const std::string encoder = writer.encoderName();
  writer.close();
  {
    std::vector<Detection> dets;
    for (const auto& d : rec.detections) dets.push_back(d.detection);
    writeMot(outDir / (seq + "_tracks_mot.txt"), dets);
    std::vector<std::int64_t> imageIds(nVideo);
    for (int j = 0; j < nVideo; ++j) imageIds[j] = j;
    writeCocoResults(outDir / (seq + "_detections_coco.json"),
                     cocoResultsFromDetections(dets, imageIds));
  }

  // --- IMU, labels, parameters, ground truth.
  job.reportProgress(0.86, "simulating the IMU suit");
  rec.imuModel.rate = options.imuRate;
  rec.imuModel.offset = options.imuOffset;
  rec.imuModel.drift = options.imuDrift;
  rec.imuModel.poseNoise = options.imuPoseNoise;
  rec.imuModel.headingDriftDegPerMin = options.imuHeadingDriftDegPerMin;
  rec.imuModel.translationDriftPerSec = options.imuTranslationDriftPerSec;
  rec.imu = simulateImu(
      rec.imuModel,
      [&](double t, SmplPose& pose, Eigen::Vector3d& pelvis) {
        const TrueBodyFrame f = body.at(t);
        pose = f.pose;
        pelvis = f.trans + body.restPelvis();
      },
      options.seconds, options.seed);
  writeImuFiles(outDir, rec, model);
  job.reportProgress(0.92, "writing labels and ground truth");
  writeLabelsPickle(outDir / (seq + "_labels.pkl"), rec);
  writeDatasetParams(outDir / "dataset_params.json", rec);
  writeGroundTruth(gtDir, rec);

  SynthSummary sum;
  sum.sequenceDir = outDir;
  sum.lidarFrames = nLidar;
  sum.videoFrames = nVideo;
  sum.imuFrames = static_cast<int>(rec.imu.times.size());
  for (int i = 0; i < nLidar; ++i) {
    sum.lidarPoints += pointCounts[i];
    sum.humanPoints += rec.humanIndices[i].size();
  }
  sum.detections = static_cast<int>(rec.detections.size());
  sum.bytesOnDisk = folderBytes(outDir);
  sum.lidarStartTime = kLidarStart;
  sum.videoEncoder = encoder;
  job.reportProgress(1.0, "done");
  log::info("synth: wrote ", outDir.string(), ": ", nLidar, " LiDAR frames, ", nVideo,
            " video frames, ", sum.imuFrames, " IMU samples");
  return sum;
}

}  // namespace s4d::synth
