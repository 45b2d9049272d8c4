#include "core/overlay/overlay_sources.h"

#include <algorithm>
#include <map>

#include "core/body/procedural_body.h"
#include "core/formats/coco_json.h"
#include "core/formats/mot_text.h"
#include "core/labels/dataset_params.h"
#include "core/labels/labels.h"
#include "core/overlay/overlay_mesh.h"
#include "core/track/box_similarity.h"

namespace s4d::overlay {
namespace fs = std::filesystem;
namespace {

bool isFile(const fs::path& p) {
  std::error_code ec;
  // Any entry by that name: a folder or a FIFO there is read, and refused by name.
  return !p.empty() && fs::exists(fs::symlink_status(p, ec));
}

std::vector<std::vector<Detection>> byFrame(const std::vector<Detection>& detections) {
  std::vector<std::vector<Detection>> out;
  for (const Detection& d : detections) {
    if (d.frame < 0) continue;
    if (static_cast<std::size_t>(d.frame) >= out.size())
      out.resize(static_cast<std::size_t>(d.frame) + 1);
    out[static_cast<std::size_t>(d.frame)].push_back(d);
  }
  return out;
}

void readDetections(const OverlayFiles& files, OverlayInputs& in) {
  std::vector<Detection> mot, coco;
  if (isFile(files.detectionsMot)) mot = readMot(files.detectionsMot);
  if (isFile(files.detectionsCoco))
    for (auto& r : readCocoResults(files.detectionsCoco)) {
      // A sequence's own detections number images by their 0-based video frame.
      r.detection.frame = static_cast<int>(r.imageId);
      coco.push_back(r.detection);
    }
  // The sequence's tracker writes both files from one list of detections: same order,
  // so a COCO skeleton takes the MOT ID of the entry at its position.
  const bool paired =
      !mot.empty() && mot.size() == coco.size() &&
      std::equal(mot.begin(), mot.end(), coco.begin(),
                 [](const Detection& a, const Detection& b) { return a.frame == b.frame; });
  if (paired)
    for (std::size_t i = 0; i < coco.size(); ++i) coco[i].trackId = mot[i].trackId;
  else if (!mot.empty() && !coco.empty())
    in.notes.push_back("skeletons are not paired with track IDs: the COCO and MOT files differ");
  std::vector<Detection> skeletons;
  for (const Detection& d : coco)
    if (d.hasKeypoints) skeletons.push_back(d);
  in.boxesByVideoFrame = byFrame(mot.empty() ? coco : mot);
  in.skeletonsByVideoFrame = byFrame(skeletons);
  if (mot.empty() && coco.empty()) in.notes.push_back("no detections: no boxes or skeletons");
}

void readPerformer(const labels::Labels& lab, OverlayInputs& in, std::size_t lidarFrames) {
  // frame_num maps label rows to LiDAR frames; point_frame names LiDAR frame ids.
  std::map<std::int64_t, std::size_t> rowOfFrameId;
  for (std::size_t i = 0; i < lab.frameNum.size(); ++i) rowOfFrameId[lab.frameNum[i]] = i;
  const auto& sp = lab.secondPerson;
  in.performerPoints.assign(lidarFrames, {});
  for (std::size_t i = 0; i < sp.pointFrame.size() && i < sp.pointClouds.size(); ++i) {
    const std::int64_t f = sp.pointFrame[i];
    if (f >= 0 && static_cast<std::size_t>(f) < lidarFrames)
      in.performerPoints[static_cast<std::size_t>(f)] = sp.pointClouds[i];
  }
  // The best motion the labels hold: the optimised one, else the IMU's.
  SmplMotion m = sp.motion;
  if (sp.optPose && sp.optPose->size() == m.poses.size()) m.poses = *sp.optPose;
  if (sp.optTrans && sp.optTrans->size() == m.poses.size())
    m.trans = *sp.optTrans;
  else if (sp.trans.size() == m.poses.size())
    m.trans = sp.trans;
  in.motionIndexOfLidarFrame.assign(lidarFrames, -1);
  for (std::size_t row = 0; row < lab.frameNum.size() && row < m.poses.size(); ++row) {
    const std::int64_t f = lab.frameNum[row];
    if (f >= 0 && static_cast<std::size_t>(f) < lidarFrames)
      in.motionIndexOfLidarFrame[static_cast<std::size_t>(f)] = static_cast<int>(row);
  }
  in.performerMotion = std::move(m);
}

}  // namespace

int findPerformerTrack(const std::vector<std::vector<Detection>>& boxesByFrame,
                       const std::vector<std::optional<Box2d>>& reference) {
  std::map<int, int> matches, presence;
  for (std::size_t f = 0; f < boxesByFrame.size(); ++f)
    for (const Detection& d : boxesByFrame[f]) {
      if (d.trackId < 0) continue;
      ++presence[d.trackId];
      if (f < reference.size() && reference[f] && track::boxIou(d.box, *reference[f]) >= 0.5)
        ++matches[d.trackId];
    }
  auto best = [](const std::map<int, int>& counts) {
    int id = -1, n = 0;
    for (const auto& [k, c] : counts)
      if (c > n) id = k, n = c;
    return id;
  };
  const int byReference = best(matches);
  return byReference >= 0 ? byReference : best(presence);
}

std::vector<std::optional<Box2d>> performerBoxesByVideoFrame(const labels::Labels& lab) {
  std::vector<std::optional<Box2d>> out;
  if (!lab.rgbFrames || !lab.rgbInfo || !(lab.rgbInfo->camera.fps > 0)) return out;
  const auto& rf = *lab.rgbFrames;
  for (std::size_t i = 0; i < rf.bbox.size() && i < rf.fileBasename.size(); ++i) {
    if (!rf.bbox[i]) continue;
    const auto frame = labels::videoFrameOfBasename(rf.fileBasename[i], lab.rgbInfo->camera.fps);
    if (!frame) continue;
    if (static_cast<std::size_t>(*frame) >= out.size()) out.resize(std::size_t(*frame) + 1);
    out[std::size_t(*frame)] = rf.bbox[i];
  }
  return out;
}

OverlayInputs loadOverlayInputs(const OverlayFiles& files, const Trajectory& trajectory,
                                std::size_t lidarFrames, const labels::Labels* labels,
                                std::shared_ptr<const BodyModel> body) {
  OverlayInputs in;
  in.lidarTrajectory = trajectory;
  readDetections(files, in);
  std::vector<std::optional<Box2d>> performerBoxes;
  std::optional<labels::Labels> read;
  if (!labels && isFile(files.labels)) labels = &read.emplace(labels::readLabels(files.labels));
  if (labels) {
    const labels::Labels& lab = *labels;
    if (lab.rgbInfo) {
      in.camera = lab.rgbInfo->camera;
      in.lidarToCamera = lab.rgbInfo->lidarToCamera;
    }
    // RGB_frames has one entry per label (LiDAR) frame, naming its video frame.
    performerBoxes = performerBoxesByVideoFrame(lab);
    readPerformer(lab, in, lidarFrames);
  } else {
    in.notes.push_back("no labels: no human points or SMPL mesh");
  }
  if (!in.camera && isFile(files.datasetParams)) {
    const labels::DatasetParams params = labels::readDatasetParams(files.datasetParams);
    if (params.rgbInfo) {
      in.camera = params.rgbInfo->camera;
      in.lidarToCamera = params.rgbInfo->lidarToCamera;
    }
  }
  if (!in.camera) in.notes.push_back("no RGB_info: nothing can be projected");
  in.performerTrack = findPerformerTrack(in.boxesByVideoFrame, performerBoxes);
  if (in.performerMotion.size() > 0) {
    in.body = body ? std::move(body)
                   : std::make_shared<const BodyModel>(files.bodyModel.empty()
                                                           ? makeProceduralBodyModel()
                                                           : BodyModel::load(files.bodyModel));
    in.shapedBody = shapeBody(*in.body, in.performerMotion.betas);
    in.bodyEdges = meshEdges(in.body->faces());
  }
  return in;
}

}  // namespace s4d::overlay
