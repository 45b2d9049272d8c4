#include "core/fit/frame_geometry.h"

#include <algorithm>
#include <limits>

#include "core/body/body_parts.h"
#include "core/body/lbs.h"
#include "core/body/visibility.h"
#include "core/fit/stable_feet.h"

namespace s4d::fit {
namespace {

constexpr std::size_t kMaxFootVertices = 12;  // per sole set: enough for a contact patch

std::vector<int> thinned(const std::vector<int>& v) {
  if (v.size() <= kMaxFootVertices) return v;
  std::vector<int> out;
  for (std::size_t k = 0; k < kMaxFootVertices; ++k)
    out.push_back(v[k * v.size() / kMaxFootVertices]);
  return out;
}

Eigen::Vector3d centroid(const VertexMatrix& verts, const std::vector<int>& ids) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const int i : ids) c += verts.row(i).transpose();
  return ids.empty() ? c : Eigen::Vector3d(c / static_cast<double>(ids.size()));
}

// The joint with the largest skinning weight of each vertex.
std::vector<int> dominantJoints(const BodyModel& model) {
  std::vector<int> out(model.vertexCount(), 0);
  const auto& entries = model.skinEntries();
  const auto& offsets = model.skinOffsets();
  for (int v = 0; v < model.vertexCount(); ++v) {
    double best = -1;
    for (int e = offsets[v]; e < offsets[v + 1]; ++e)
      if (entries[e].weight > best) best = entries[e].weight, out[v] = entries[e].index;
  }
  return out;
}

// Height of the set's lowest vertex above its local scene plane (NaN: no scene there).
double lowestHeight(const SceneIndex& scene, const VertexMatrix& verts, const std::vector<int>& ids,
                    double radius) {
  double lowest = std::numeric_limits<double>::quiet_NaN();
  for (const int i : ids) {
    const Eigen::Vector3d p = verts.row(i).transpose();
    const auto plane = scene.localPlane(p, radius);
    if (!plane) continue;
    const double h = plane->signedDistance(p);
    if (!(h >= lowest)) lowest = h;
  }
  return lowest;
}

double lowestZ(const VertexMatrix& verts, const std::vector<int>& ids) {
  double z = std::numeric_limits<double>::infinity();
  for (const int i : ids) z = std::min(z, verts(i, 2));
  return z;
}

// Without a scene: each sole's height above the lowest it gets within about a second (a
// foot at a jump's apex moves slowly, but far above where it stood).
std::vector<std::array<double, 4>> heightsAboveLocalLowest(
    const std::vector<std::array<double, 4>>& z) {
  constexpr int kReach = 20;  // frames each side
  const int n = static_cast<int>(z.size());
  std::vector<std::array<double, 4>> out(n);
  for (int i = 0; i < n; ++i)
    for (int s = 0; s < 4; ++s) {
      double low = z[i][s];
      for (int j = std::max(0, i - kReach); j <= std::min(n - 1, i + kReach); ++j)
        low = std::min(low, z[j][s]);
      out[i][s] = z[i][s] - low;
    }
  return out;
}

}  // namespace

BodyGeometry computeBodyGeometry(const FitInput& input, int first, int last,
                                 const FitOptions& options, JobContext& job) {
  input.check();
  const int n = static_cast<int>(input.frames.size());
  if (first < 0 || last >= n || first > last)
    throw InvalidArgument("fit: frame range " + std::to_string(first) + ":" + std::to_string(last) +
                          " outside the " + std::to_string(n) + " input frames");
  const BodyModel& model = *input.model;
  const ShapedBody shaped = shapeBody(model, input.betas);
  const FootVertexSets feet = findFootVertices(model);
  const std::array<std::vector<int>, 4> sets = {thinned(feet.leftHeel), thinned(feet.leftToe),
                                                thinned(feet.rightHeel), thinned(feet.rightToe)};
  BodyGeometry g;
  g.restPelvis = shaped.joints.row(0).transpose();
  g.parents = model.parents();
  const std::vector<int> skinJoint = dominantJoints(model);
  g.frames.resize(last - first + 1);

  // Sole centroids and heights of the IMU motion on [first-w, last+w] for the stability test.
  const int window = std::max(1, options.stableFootWindow);
  const int lo = std::max(0, first - window), hi = std::min(n - 1, last + window);
  SoleTrack soles;
  soles.times.resize(hi - lo + 1);
  soles.centres.resize(hi - lo + 1);
  const bool heights = options.stableFootHeight > 0;
  const bool sceneHeights = heights && input.scene && input.scene->size() > 0;
  if (heights) soles.heights.resize(hi - lo + 1);
  LidarSamplingOptions sampling;
  sampling.azimuthResolution = sampling.elevationResolution = options.sampleResolution;
  for (int i = lo; i <= hi; ++i) {
    job.throwIfCancelled();
    const FitFrame& f = input.frames[i];
    const BodyFrame body = evaluateFrame(model, shaped, f.imuPose, f.imuTrans, true);
    soles.times[i - lo] = f.time;
    for (int s = 0; s < 4; ++s) {
      soles.centres[i - lo][s] = centroid(body.vertices, sets[s]);
      if (sceneHeights)
        soles.heights[i - lo][s] =
            lowestHeight(*input.scene, body.vertices, sets[s], options.contactRadius);
      else if (heights)
        soles.heights[i - lo][s] = lowestZ(body.vertices, sets[s]);
    }
    if (i < first || i > last) continue;
    FrameGeometry& fg = g.frames[i - first];
    const Eigen::Vector3d origin = g.restPelvis + f.imuTrans;
    fg.imuRotation = rodrigues(Eigen::Vector3d(f.imuPose[0], f.imuPose[1], f.imuPose[2]));
    for (int j = 0; j < 24; ++j) {
      fg.jointOffsets[j] = body.joints.row(j).transpose() - origin;
      fg.jointRotations[j] = body.transforms.rotation[j];
    }
    for (int s = 0; s < 4; ++s)
      for (const int v : sets[s]) {
        fg.footOffsets[s].push_back(body.vertices.row(v).transpose() - origin);
        fg.footJoints[s].push_back(skinJoint[v]);
      }
    if (!f.humanPoints.empty()) {
      const auto samples =
          sampleVisibleSurface(body.vertices, model.faces(), f.sensorPosition, sampling);
      fg.sampleOffsets.reserve(samples.size());
      fg.sampleNormals.reserve(samples.size());
      fg.sampleJoints.reserve(samples.size());
      for (const auto& s : samples) {
        const auto face = model.faces().row(s.face);
        const Eigen::Vector3d a = body.vertices.row(face[0]).transpose();
        const Eigen::Vector3d b = body.vertices.row(face[1]).transpose();
        const Eigen::Vector3d c = body.vertices.row(face[2]).transpose();
        const Eigen::Vector3d nrm = (b - a).cross(c - a);
        if (nrm.norm() < 1e-12) continue;
        fg.sampleOffsets.push_back(s.point - origin);
        fg.sampleNormals.push_back(nrm.normalized());
        fg.sampleJoints.push_back(skinJoint[face[0]]);
      }
    }
    job.reportProgress(static_cast<double>(i - first + 1) / (last - first + 1),
                       "precomputing body geometry");
  }
  StableFootRule rule;
  rule.speed = options.stableFootSpeed;
  rule.window = window;
  rule.maxHeight = heights ? options.stableFootHeight : 0.0;
  if (heights && !sceneHeights) soles.heights = heightsAboveLocalLowest(soles.heights);
  const auto planted = plantedSoles(soles, first - lo, last - lo, rule);
  for (int i = first; i <= last; ++i) g.frames[i - first].footStable = planted[i - first];
  return g;
}

}  // namespace s4d::fit
