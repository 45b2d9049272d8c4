#include <algorithm>
#include <vector>

#include "core/base/error.h"
#include "core/mocap/bvh_to_smpl.h"
#include "core/npz/npz.h"

namespace s4d::mocap {

void writeSmplMotionNpz(const std::filesystem::path& path, const SmplMotion& motion) {
  const std::uint64_t n = motion.size();
  if (motion.trans.size() != n)
    throw InvalidArgument("writeSmplMotionNpz: poses and trans differ in length");
  std::vector<double> poses, trans;
  poses.reserve(n * 72);
  trans.reserve(n * 3);
  for (std::uint64_t i = 0; i < n; ++i) {
    poses.insert(poses.end(), motion.poses[i].begin(), motion.poses[i].end());
    trans.insert(trans.end(), {motion.trans[i].x(), motion.trans[i].y(), motion.trans[i].z()});
  }
  NpzWriter npz(path);
  npz.add("poses", NpyArray::fromValues<double>({n, 72}, poses));
  npz.add("trans", NpyArray::fromValues<double>({n, 3}, trans));
  const std::vector<double> betas(motion.betas.begin(), motion.betas.end());
  npz.add("betas", NpyArray::fromValues<double>({10}, betas));
  npz.add("mocap_framerate",
          NpyArray::fromValues<double>({}, std::vector<double>{motion.framerate}));
  npz.close();
}

SmplMotion readSmplMotionNpz(const std::filesystem::path& path) {
  const NpzReader npz(path);
  for (const char* key : {"poses", "trans"})
    if (!npz.contains(key)) throw FormatError(path.string(), std::string("no array '") + key + "'");
  const NpyArray poses = npz.read("poses"), trans = npz.read("trans");
  poses.expectShape({-1, 72});
  trans.expectShape({static_cast<std::int64_t>(poses.dim(0)), 3});
  poses.expectFinite();
  trans.expectFinite();
  SmplMotion m;
  const std::vector<double> p = poses.toDoubles(), t = trans.toDoubles();
  m.poses.resize(poses.dim(0));
  m.trans.resize(poses.dim(0));
  for (std::size_t k = 0; k < m.poses.size(); ++k) {
    std::copy_n(p.begin() + 72 * static_cast<std::ptrdiff_t>(k), 72, m.poses[k].begin());
    m.trans[k] = Eigen::Vector3d(t[3 * k], t[3 * k + 1], t[3 * k + 2]);
  }
  if (npz.contains("betas")) {
    const NpyArray b = npz.read("betas");
    b.expectFinite();
    const std::vector<double> v = b.toDoubles();
    // AMASS-style files carry 16 shape coefficients; SMPL uses the first 10.
    for (std::size_t i = 0; i < std::min<std::size_t>(10, v.size()); ++i) m.betas[i] = v[i];
  }
  m.framerate = 100.0;
  if (npz.contains("mocap_framerate")) {
    const NpyArray r = npz.read("mocap_framerate");
    r.expectFinite();
    if (r.count() != 1 || !(r.valueAt(0) > 0))
      throw FormatError(path.string(), "mocap_framerate must be one positive number");
    m.framerate = r.valueAt(0);
  }
  return m;
}

}  // namespace s4d::mocap
