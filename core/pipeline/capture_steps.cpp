#include "core/pipeline/capture_steps.h"

#include <algorithm>
#include <chrono>
#include <memory>

#include "core/base/error.h"
#include "core/formats/bvh.h"
#include "core/formats/coco_json.h"
#include "core/formats/mot_text.h"
#include "core/mapping/map_input.h"
#include "core/pointcloud/pcd.h"
#include "core/sequence/sequence_layout.h"
#include "core/video/video_reader.h"

namespace s4d::pipeline {
namespace fs = std::filesystem;
namespace {

std::string sequenceName(const fs::path& seq) {
  std::string name = fs::weakly_canonical(seq).filename().string();
  return name.empty() ? std::string("scene") : name;
}

// HOG finds people of about 100-400 px best: frames are resized to about this height.
constexpr double kAutoScaleHeight = 540.0;

void refuseExisting(const fs::path& out, bool overwrite) {
  if (!overwrite && fs::exists(out)) throw OutputExists(out.string());
}

}  // namespace

fs::path defaultMapPath(const fs::path& seq) {
  return seq / "lidar_data" / (sequenceName(seq) + "_map.pcd");
}
fs::path defaultMeshPath(const fs::path& seq) {
  return seq / "lidar_data" / (sequenceName(seq) + "_mesh.ply");
}
fs::path defaultDetectionsPath(const fs::path& seq, bool coco) {
  return seq /
         (sequenceName(seq) + (coco ? "_detections_hog_coco.json" : "_detections_hog_mot.txt"));
}
fs::path defaultVideoDetectionsPath(const fs::path& video, bool coco) {
  return video.parent_path() /
         (video.stem().string() + (coco ? "_detections_hog_coco.json" : "_detections_hog_mot.txt"));
}
fs::path defaultMotionPath(const fs::path& bvh) {
  return bvh.parent_path() / (bvh.stem().string() + ".npz");
}

MapBuildOutcome buildSceneMapFiles(const MapBuildRequest& r, JobContext& job) {
  r.map.check();
  if (r.mesh) r.meshOptions.check();
  MapBuildOutcome o;
  o.map = r.out.empty() ? defaultMapPath(r.sequence) : r.out;
  if (r.mesh) o.mesh = r.meshOut.empty() ? defaultMeshPath(r.sequence) : r.meshOut;
  refuseExisting(o.map, r.overwrite);
  if (r.mesh) refuseExisting(o.mesh, r.overwrite);
  const auto start = std::chrono::steady_clock::now();
  mapping::MapInput input = mapping::openSequenceMapInput(r.sequence);
  o.frames = input.size();
  if (!r.refined.empty())
    o.refinedFrames = input.useRefinedPoses(mapping::refinedTrajectory(input.poses, r.refined));
  std::unique_ptr<mapping::SceneMapBuilder> builder;
  SubJobContext mapJob(job, 0.0, r.mesh ? 0.6 : 1.0);
  mapping::SceneMapResult map = mapping::buildSceneMap(input, r.map, mapJob, &builder);
  TriangleMesh mesh;
  if (r.mesh) {
    SubJobContext meshJob(job, 0.6, 1.0);
    mesh = mapping::buildSceneMesh(input, *builder, r.meshOptions, meshJob, &o.meshStats);
  }
  job.throwIfCancelled();  // nothing written for a cancelled build
  writePcd(o.map, map.cloud);
  if (r.mesh) mapping::writeMeshPly(o.mesh, mesh);
  o.points = map.cloud.size();
  o.stats = map.stats;
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return o;
}

DetectOutcome detectPeopleToFile(const DetectRequest& r, JobContext& job) {
  if (r.run.stride < 1) throw InvalidArgument("the detection stride must be at least 1");
  DetectOutcome o;
  if (!r.video.empty()) {
    o.video = r.video;
    o.out = r.out.empty() ? defaultVideoDetectionsPath(r.video, r.coco) : r.out;
  } else {
    const SequenceLayout layout = discoverSequence(r.sequence);
    if (layout.video.empty()) throw FormatError(r.sequence.string(), "the sequence has no video");
    o.video = layout.video;
    o.out = r.out.empty() ? defaultDetectionsPath(layout.root, r.coco) : r.out;
  }
  refuseExisting(o.out, r.overwrite);
  VideoReader video(o.video);
  detect::HogDetectorOptions hogOptions = r.hog;
  if (hogOptions.imageScale <= 0) {
    const int h = video.info().height;
    hogOptions.imageScale = h > 0 ? std::clamp(kAutoScaleHeight / h, 0.5, 3.0) : 1.0;
  }
  o.imageScale = hogOptions.imageScale;
  detect::HogPersonDetector hog(hogOptions);
  o.detector = hog.name();
  o.result = detect::detectPeopleInVideo(video, hog, r.run, &job);
  job.throwIfCancelled();
  if (!r.coco) {
    writeMot(o.out, o.result.detections);
  } else {
    std::vector<std::int64_t> imageIds(std::size_t(video.frameCount()));
    for (std::size_t i = 0; i < imageIds.size(); ++i) imageIds[i] = std::int64_t(i);
    writeCocoResults(o.out, cocoResultsFromDetections(o.result.detections, imageIds));
  }
  return o;
}

BvhConvertOutcome convertBvhToFile(const BvhConvertRequest& r, JobContext& job) {
  BvhConvertOutcome o;
  o.out = r.out.empty() ? defaultMotionPath(r.bvh) : r.out;
  refuseExisting(o.out, r.overwrite);
  const BvhMotion bvh = readBvh(r.bvh, &job);
  o.result = mocap::convertBvhToSmpl(bvh, r.bvh.string(), r.options, &job);
  for (int j = 0; j < mocap::kSmplJointCount; ++j) {
    const int b = o.result.map.bvhJoint[j];
    if (b < 0) continue;
    const BvhJoint& joint = bvh.joints[std::size_t(b)];
    o.sourceJoints[j] =
        joint.endSite ? bvh.joints[std::size_t(joint.parent)].name + "/End" : joint.name;
  }
  job.throwIfCancelled();
  mocap::writeSmplMotionNpz(o.out, o.result.motion);
  return o;
}

}  // namespace s4d::pipeline
