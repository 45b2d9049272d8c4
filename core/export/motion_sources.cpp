#include "core/export/motion_sources.h"

#include <cmath>
#include <filesystem>

#include "core/base/error.h"
#include "core/eval/glamr_import.h"
#include "core/labels/labels.h"
#include "core/npz/npy.h"
#include "core/npz/npz.h"
#include "core/pipeline/ground_truth.h"
#include "core/sequence/sequence.h"

namespace s4d {
namespace {

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// The truth's rows on the capture's LiDAR frames, paired by their lidar_tstamps; rows at no
// frame's time are left out.
FramedMotion groundTruthOnLidarFrames(const SequenceLayout& layout,
                                      const std::filesystem::path& path,
                                      const LidarTimeline* lidar) {
  const pipeline::GroundTruthMotion truth = pipeline::readGroundTruth(path);
  std::shared_ptr<Sequence> sequence;
  if (!lidar) {  // the caller has not opened the sequence: its frames' times are all it needs
    SequenceOpenOptions open;
    open.summarizeStreams = false;
    sequence = Sequence::open(layout.root, open);
    lidar = &sequence->lidarTimeline();
  }
  const std::vector<std::int64_t> ids = pipeline::truthFrameIds(truth, *lidar);
  FramedMotion out;
  out.source = path.string();
  out.motion.betas = truth.motion.betas;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    if (ids[k] < 0) continue;
    out.motion.poses.push_back(truth.motion.poses[k]);
    out.motion.trans.push_back(truth.motion.trans[k]);
    out.frameIds.push_back(ids[k]);
  }
  if (out.frameIds.empty())
    throw FormatError(path.string(), "no row's lidar_tstamps is the time of a LiDAR frame of " +
                                         layout.root.string());
  return out;
}

FramedMotion readMotionNpz(const std::filesystem::path& path) {
  const NpzReader npz(path);
  const std::string file = path.string();
  for (const char* name : {"poses", "trans"}) {
    if (!npz.contains(name)) throw FormatError(file, std::string("missing array '") + name + "'");
  }
  const NpyArray poses = npz.read("poses");
  poses.expectShape({-1, 72});
  poses.expectFinite();
  const auto n = poses.dim(0);
  const NpyArray trans = npz.read("trans");
  trans.expectShape({static_cast<std::int64_t>(n), 3});
  trans.expectFinite();
  FramedMotion out;
  out.source = file;
  const std::vector<double> p = poses.toDoubles(), t = trans.toDoubles();
  out.motion.poses.resize(n);
  out.motion.trans.resize(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    std::copy_n(p.begin() + 72 * i, 72, out.motion.poses[i].begin());
    out.motion.trans[i] = Eigen::Vector3d(t[3 * i], t[3 * i + 1], t[3 * i + 2]);
  }
  if (npz.contains("betas")) {
    const NpyArray b = npz.read("betas");
    b.expectFinite();
    const std::vector<double> v = b.toDoubles();
    if (v.size() < 10) throw FormatError(file, "array 'betas': fewer than 10 values");
    std::copy_n(v.begin(), 10, out.motion.betas.begin());
  }
  if (npz.contains("frames")) {
    const NpyArray f = npz.read("frames");
    f.expectShape({static_cast<std::int64_t>(n)});
    out.frameIds = f.toInt64s();
  }
  return out;
}

FramedMotion readLabelsTruth(const std::filesystem::path& path) {
  const labels::Labels l = labels::readLabels(path);
  const auto& sp = l.secondPerson;
  if (!sp.optPose || !sp.optTrans) {
    throw FormatError(path.string(), "second_person has no opt_pose/opt_trans to compare with");
  }
  if (sp.optPose->size() != sp.optTrans->size() || sp.optPose->size() != l.frameNum.size()) {
    throw FormatError(path.string(),
                      "second_person opt_pose, opt_trans and frame_num differ in "
                      "length");
  }
  FramedMotion out;
  out.source = path.string();
  out.motion.poses = *sp.optPose;
  out.motion.trans = *sp.optTrans;
  out.motion.betas = sp.motion.betas;
  out.motion.gender = sp.motion.gender;
  out.motion.framerate = l.framerate;
  out.frameIds = l.frameNum;
  return out;
}

}  // namespace

FramedMotion readReferenceMotion(const SequenceLayout& layout, const std::string& spec,
                                 const LidarTimeline* lidar) {
  if (spec == "ground_truth") {
    const auto path = layout.root / "ground_truth" / "smpl_gt.npz";
    if (!std::filesystem::is_regular_file(path)) {
      throw FormatError(path.string(), "no ground truth (only generated sequences have one)");
    }
    return groundTruthOnLidarFrames(layout, path, lidar);
  }
  if (endsWith(spec, ".npz")) return readMotionNpz(spec);
  if (endsWith(spec, ".pkl")) return readLabelsTruth(spec);
  throw InvalidArgument("--reference expects ground_truth, FILE.npz or FILE.pkl, got '" + spec +
                        "'");
}

FramedMotion readEstimateMotion(const std::string& spec) {
  const std::string prefix = "glamr:";
  if (spec.rfind(prefix, 0) != 0) {
    throw InvalidArgument("--estimate expects glamr:FILE, got '" + spec + "'");
  }
  FramedMotion out;
  out.source = spec.substr(prefix.size());
  out.motion = eval::readGlamrMotion(out.source);
  return out;
}

}  // namespace s4d
