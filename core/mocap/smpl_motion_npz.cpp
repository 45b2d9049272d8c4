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

}  // namespace s4d::mocap
