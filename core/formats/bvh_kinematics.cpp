// BvhMotion helpers and forward kinematics.

#include <algorithm>
#include <cmath>

#include "core/base/error.h"
#include "core/formats/bvh.h"

namespace s4d {

namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

Eigen::Vector3d unitAxis(int axis) {
  return Eigen::Vector3d::Unit(axis);
}

}  // namespace

const char* bvhChannelName(BvhChannel channel) {
  switch (channel) {
    case BvhChannel::Xposition:
      return "Xposition";
    case BvhChannel::Yposition:
      return "Yposition";
    case BvhChannel::Zposition:
      return "Zposition";
    case BvhChannel::Xrotation:
      return "Xrotation";
    case BvhChannel::Yrotation:
      return "Yrotation";
    case BvhChannel::Zrotation:
      return "Zrotation";
  }
  return "?";
}

int BvhMotion::jointCount() const {
  int n = 0;
  for (const BvhJoint& j : joints) n += j.endSite ? 0 : 1;
  return n;
}

int BvhMotion::findJoint(std::string_view name) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (!joints[i].endSite && joints[i].name == name) return static_cast<int>(i);
  return -1;
}

int BvhMotion::addJoint(std::string name, int parent, const Eigen::Vector3d& offset,
                        std::vector<BvhChannel> channels) {
  if (parent < -1 || parent >= static_cast<int>(joints.size()))
    throw InvalidArgument("BVH joint '" + name + "': parent index out of range");
  if (parent >= 0 && joints[std::size_t(parent)].endSite)
    throw InvalidArgument("BVH joint '" + name + "': an End Site cannot have children");
  if (!values.empty()) throw InvalidArgument("BVH: add joints before setting frames");
  BvhJoint j;
  j.name = std::move(name);
  j.parent = parent;
  j.offset = offset;
  j.channels = std::move(channels);
  j.firstChannel = channelCount;
  channelCount += static_cast<int>(j.channels.size());
  joints.push_back(std::move(j));
  return static_cast<int>(joints.size()) - 1;
}

int BvhMotion::addEndSite(int parent, const Eigen::Vector3d& offset) {
  if (parent < 0) throw InvalidArgument("BVH: an End Site needs a parent joint");
  const int index = addJoint("End Site", parent, offset, {});
  joints.back().endSite = true;
  return index;
}

void BvhMotion::resizeFrames(int count) {
  if (count < 0) throw InvalidArgument("BVH: negative frame count");
  frameCount = count;
  values.assign(std::size_t(count) * std::size_t(channelCount), 0.0);
}

Eigen::Quaterniond bvhLocalRotation(const BvhJoint& joint, const double* frameValues) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (std::size_t c = 0; c < joint.channels.size(); ++c) {
    const BvhChannel ch = joint.channels[c];
    if (!isRotationChannel(ch)) continue;
    const double angle = frameValues[joint.firstChannel + int(c)] * kDegToRad;
    q = q * Eigen::Quaterniond(Eigen::AngleAxisd(angle, unitAxis(channelAxis(ch))));
  }
  return q;
}

void setBvhLocalRotation(const BvhJoint& joint, const Eigen::Quaterniond& rotation,
                         double* frameValues) {
  int columns[3], axes[3], n = 0;
  for (std::size_t c = 0; c < joint.channels.size(); ++c) {
    if (!isRotationChannel(joint.channels[c])) continue;
    if (n < 3) {
      columns[n] = joint.firstChannel + int(c);
      axes[n] = channelAxis(joint.channels[c]);
    }
    ++n;
  }
  if (n != 3 || axes[0] == axes[1] || axes[1] == axes[2] || axes[0] == axes[2])
    throw InvalidArgument("BVH joint '" + joint.name +
                          "': setting a rotation needs exactly three rotation channels about "
                          "different axes");
  // R = Ri(a) Rj(b) Rk(c) (Tait-Bryan). sign is +1 for cyclic orders (XYZ, YZX, ZXY).
  const int i = axes[0], j = axes[1], k = axes[2];
  const double sign = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
  const Eigen::Matrix3d r = rotation.normalized().toRotationMatrix();
  const double sinB = std::clamp(sign * r(i, k), -1.0, 1.0);
  double a, b = std::asin(sinB), c;
  if (std::abs(sinB) < 1.0 - 1e-12) {
    a = std::atan2(-sign * r(j, k), r(k, k));
    c = std::atan2(-sign * r(i, j), r(i, i));
  } else {
    // Gimbal lock: only a +- c is defined; put it all in the first angle.
    a = std::atan2(sign * r(k, j), r(j, j));
    c = 0.0;
  }
  frameValues[columns[0]] = a / kDegToRad;
  frameValues[columns[1]] = b / kDegToRad;
  frameValues[columns[2]] = c / kDegToRad;
}

void computeBvhPose(const BvhMotion& motion, int frame, BvhPose& out,
                    const BvhKinematicsOptions& options) {
  if (frame < 0 || frame >= motion.frameCount)
    throw InvalidArgument("BVH frame " + std::to_string(frame) + " out of range 0.." +
                          std::to_string(motion.frameCount - 1));
  const double* values = motion.frame(frame);
  const std::size_t n = motion.joints.size();
  out.positions.resize(n);
  out.rotations.resize(n);
  for (std::size_t index = 0; index < n; ++index) {
    const BvhJoint& joint = motion.joints[index];
    Eigen::Vector3d local = joint.offset;
    for (std::size_t c = 0; c < joint.channels.size(); ++c) {
      const BvhChannel ch = joint.channels[c];
      if (isRotationChannel(ch)) continue;
      const int axis = channelAxis(ch);
      const double v = values[joint.firstChannel + int(c)];
      local[axis] = options.positionChannelsAddToOffset ? local[axis] + v : v;
    }
    local *= options.scale;
    const Eigen::Quaterniond rotation = bvhLocalRotation(joint, values);
    if (joint.parent < 0) {
      out.positions[index] = local;
      out.rotations[index] = rotation;
    } else {
      const auto p = std::size_t(joint.parent);
      out.positions[index] = out.positions[p] + out.rotations[p] * local;
      out.rotations[index] = out.rotations[p] * rotation;
    }
  }
}

}  // namespace s4d
