// buildFrameOverlay: the layers of one video frame from the sequence's overlay inputs.
#include <cmath>

#include "core/overlay/overlay_mesh.h"
#include "core/overlay/overlay_projection.h"
#include "core/overlay/overlay_sources.h"

namespace s4d::overlay {
namespace {

constexpr Rgb kUntracked{200, 200, 200};
constexpr Rgb kMeshColour{120, 200, 255};
constexpr Rgb kPerformerPointColour{255, 60, 200};

Rgb colourOf(int trackId) {
  return trackId >= 0 ? trackColour(trackId) : kUntracked;
}

void addSkeleton(const Detection& d, double minConf, FrameOverlay& out) {
  const Rgb colour = colourOf(d.trackId);
  const auto& k = d.keypoints;
  auto ok = [&](int j) {
    return k[j].confidence >= minConf && std::isfinite(k[j].x) && std::isfinite(k[j].y);
  };
  for (const auto& bone : cocoBones())
    if (ok(bone[0]) && ok(bone[1]))
      out.skeletonBones.push_back({Eigen::Vector2f(float(k[bone[0]].x), float(k[bone[0]].y)),
                                   Eigen::Vector2f(float(k[bone[1]].x), float(k[bone[1]].y)),
                                   colour});
  for (int j = 0; j < kCocoJointCount; ++j)
    if (ok(j)) out.keypoints.push_back({Eigen::Vector2f(float(k[j].x), float(k[j].y)), colour});
}

template <class T>
const T* at(const std::vector<T>& v, int i) {
  return i >= 0 && static_cast<std::size_t>(i) < v.size() ? &v[static_cast<std::size_t>(i)]
                                                          : nullptr;
}

}  // namespace

FrameOverlay buildFrameOverlay(const OverlayInputs& in, const OverlayRequest& r) {
  FrameOverlay out;
  out.videoFrame = r.videoFrame;
  out.lidarFrame = r.lidarFrame;
  const auto& boxesByFrame = r.trackBoxes ? r.trackBoxes->byVideoFrame : in.boxesByVideoFrame;
  const int performer = r.trackBoxes ? r.trackBoxes->performerTrack : in.performerTrack;
  if (r.layers.boxes)
    if (const auto* boxes = at(boxesByFrame, r.videoFrame))
      for (const Detection& d : *boxes)
        out.boxes.push_back({d.box, d.trackId, d.trackId >= 0 && d.trackId == performer, d.score,
                             colourOf(d.trackId)});
  if (r.layers.skeletons)
    if (const auto* skeletons = at(in.skeletonsByVideoFrame, r.videoFrame))
      for (const Detection& d : *skeletons) addSkeleton(d, r.minKeypointConfidence, out);

  const bool wants3d = r.layers.lidarPoints || r.layers.mesh || r.layers.performerPoints;
  const TimedPose* pose = at(in.lidarTrajectory, r.lidarFrame);
  const auto& intrinsics = r.camera ? r.camera : in.camera;
  if (!wants3d || !intrinsics || !pose) return out;
  const OverlayCamera camera(*intrinsics,
                             worldToCamera(*pose, r.lidarToCamera.value_or(in.lidarToCamera)));
  if (r.layers.lidarPoints && r.lidarCloud)
    out.lidarPoints = projectPoints(camera, r.lidarCloud->xyz);
  if (r.layers.performerPoints)
    if (const auto* pts = at(in.performerPoints, r.lidarFrame)) {
      PointOverlayOptions o;
      o.fixedColour = kPerformerPointColour;
      out.performerPoints = projectPoints(camera, *pts, o);
    }
  if (r.layers.mesh && in.body)
    if (const int* row = at(in.motionIndexOfLidarFrame, r.lidarFrame); row && *row >= 0) {
      const auto i = static_cast<std::size_t>(*row);
      const BodyFrame body = evaluateFrame(*in.body, in.shapedBody, in.performerMotion.poses[i],
                                           in.performerMotion.trans[i]);
      if (r.layers.meshFilled)
        out.meshTriangles = projectFilledMesh(camera, body.vertices, in.body->faces(), kMeshColour);
      else
        out.meshEdges = projectWireframe(camera, body.vertices, in.bodyEdges, kMeshColour);
    }
  return out;
}

}  // namespace s4d::overlay
