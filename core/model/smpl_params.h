#pragma once
// SMPL parameters of a motion: per frame 72 axis-angle pose values (global orientation
// first, then 23 body joints) and a translation; one shape (10 betas) for the sequence.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace s4d {

using SmplPose = std::array<double, 72>;

struct SmplMotion {
  std::vector<SmplPose> poses;
  std::vector<Eigen::Vector3d> trans;
  std::array<double, 10> betas{};
  std::string gender = "male";
  std::vector<double> times;  // per frame, seconds on the motion's own clock (may be empty)
  double framerate = 0;

  std::size_t size() const { return poses.size(); }
};

}  // namespace s4d
