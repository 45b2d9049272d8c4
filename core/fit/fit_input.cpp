#include "core/fit/fit_input.h"

#include <cmath>
#include <unordered_map>
#include <unordered_set>

#include "core/base/error.h"
#include "core/body/procedural_body.h"
#include "core/labels/labels.h"
#include "core/pointcloud/ply.h"
#include "core/sequence/labels_timeline.h"
#include "core/sequence/sequence.h"
#include "core/sequence/sequence_layout.h"

namespace s4d::fit {
namespace fs = std::filesystem;

void FitInput::check() const {
  if (!model) throw InvalidArgument("fit input: no body model");
  if (!frameIds.empty() && frameIds.size() != frames.size())
    throw InvalidArgument("fit input: frame ids and frames differ in count");
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const FitFrame& f = frames[i];
    bool finite = std::isfinite(f.time) && f.imuTrans.allFinite() && f.sensorPosition.allFinite();
    for (const double v : f.imuPose) finite = finite && std::isfinite(v);
    for (const auto& p : f.humanPoints) finite = finite && p.allFinite();
    if (!finite) throw InvalidArgument("fit input: frame " + std::to_string(i) + " has NaNs");
  }
}

std::vector<Eigen::Vector3f> scenePointsNear(const std::vector<Eigen::Vector3f>& points,
                                             const std::vector<Eigen::Vector3d>& centres,
                                             double margin) {
  // Horizontal cells of `margin` around the centres; a point is kept when its cell or a
  // neighbour holds a centre within the margin.
  const auto key = [margin](double x, double y) {
    return (static_cast<std::int64_t>(std::floor(x / margin)) << 32) ^
           (static_cast<std::int64_t>(std::floor(y / margin)) & 0xffffffff);
  };
  std::unordered_map<std::int64_t, std::vector<Eigen::Vector2d>> cells;
  for (const auto& c : centres) cells[key(c.x(), c.y())].push_back(c.head<2>());
  std::vector<Eigen::Vector3f> kept;
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    bool near = false;
    for (int dx = -1; dx <= 1 && !near; ++dx)
      for (int dy = -1; dy <= 1 && !near; ++dy) {
        const auto it = cells.find(key(p.x() + dx * margin, p.y() + dy * margin));
        if (it == cells.end()) continue;
        for (const auto& c : it->second)
          if ((c - p.head<2>().cast<double>()).squaredNorm() <= margin * margin) {
            near = true;
            break;
          }
      }
    if (near) kept.push_back(p);
  }
  return kept;
}

FitInput loadFitInput(const fs::path& sequenceDir, const FitInputLoadOptions& options,
                      JobContext& job) {
  const SequenceLayout layout = discoverSequence(sequenceDir);
  if (layout.labels.empty())
    throw FormatError(sequenceDir.string(), "no <seq>_labels.pkl in the sequence folder");
  job.reportProgress(0.0, "reading labels");
  const labels::Labels lab = labels::readLabels(layout.labels);
  const std::string file = layout.labels.string();
  const auto& sp = lab.secondPerson;
  const std::size_t n = lab.frameNum.size();
  if (n == 0) throw FormatError(file, "frame_num is empty");
  if (sp.motion.poses.size() != n || sp.motion.trans.size() != n)
    throw FormatError(file, "second_person pose/mocap_trans do not have one row per frame_num");
  const auto& traj = lab.firstPerson.lidarTraj;
  if (traj.size() != n)
    throw FormatError(file, "first_person lidar_traj does not have one row per frame_num");
  if (sp.pointFrame.size() != sp.pointClouds.size())
    throw FormatError(file, "second_person point_frame and point_clouds differ in length");
  {  // the labels must sit on the capture's frames, as segment and export check
    SequenceOpenOptions open;
    open.summarizeStreams = false;
    requireLabelsOnTimeline(lab, file, Sequence::open(sequenceDir, open)->lidarTimeline());
  }

  FitInput in;
  in.model = std::make_shared<const BodyModel>(
      options.modelNpz.empty() ? makeProceduralBodyModel() : BodyModel::load(options.modelNpz));
  in.betas = sp.motion.betas;
  in.frameIds = lab.frameNum;
  in.frames.resize(n);
  std::unordered_map<std::int64_t, std::size_t> indexOfId;
  for (std::size_t i = 0; i < n; ++i) {
    indexOfId[lab.frameNum[i]] = i;
    FitFrame& f = in.frames[i];
    f.imuPose = sp.motion.poses[i];
    f.imuTrans = sp.motion.trans[i];
    f.sensorPosition = Eigen::Vector3d(traj[i][1], traj[i][2], traj[i][3]);
    f.time = traj[i][8];
  }
  for (std::size_t k = 0; k < sp.pointFrame.size(); ++k) {
    const auto it = indexOfId.find(sp.pointFrame[k]);
    if (it == indexOfId.end())
      throw FormatError(file, "second_person point_frame " + std::to_string(sp.pointFrame[k]) +
                                  " is not in frame_num");
    auto& pts = in.frames[it->second].humanPoints;
    pts.reserve(sp.pointClouds[k].size());
    for (const auto& p : sp.pointClouds[k])
      if (p.allFinite()) pts.push_back(p.cast<double>());
  }
  try {
    in.check();
  } catch (const InvalidArgument& e) {
    throw FormatError(file, e.what());
  }
  job.throwIfCancelled();

  if (options.loadScene && !layout.sceneMap.empty() && layout.sceneMap.extension() == ".ply") {
    job.reportProgress(0.5, "reading the scene map");
    const PointCloud map = readPlyCloud(layout.sceneMap);
    std::vector<Eigen::Vector3d> centres;
    for (const auto& f : in.frames) centres.push_back(f.imuTrans);
    in.scene =
        std::make_shared<const SceneIndex>(scenePointsNear(map.xyz, centres, options.sceneMargin));
  }
  job.reportProgress(1.0, "input ready");
  return in;
}

}  // namespace s4d::fit
