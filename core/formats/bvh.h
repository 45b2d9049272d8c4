#pragma once
// BVH motion capture files (Biovision hierarchy, as written by Noitom Axis, CMU/ASF
// converters, MotionBuilder, Blender): the joint hierarchy, the per-frame channel values,
// forward kinematics and a writer.
//
// Conventions of the format, kept here: rotation channels are Euler angles in degrees,
// applied in the order they are listed (CHANNELS ... Zrotation Xrotation Yrotation gives
// R = Rz * Rx * Ry); a joint's world transform is parent * translate(local) * rotate(local).

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace s4d {

class JobContext;

enum class BvhChannel : std::uint8_t {
  Xposition,
  Yposition,
  Zposition,
  Xrotation,
  Yrotation,
  Zrotation
};
const char* bvhChannelName(BvhChannel channel);
inline bool isRotationChannel(BvhChannel c) {
  return c >= BvhChannel::Xrotation;
}
// 0, 1, 2 for X, Y, Z.
inline int channelAxis(BvhChannel c) {
  return static_cast<int>(c) % 3;
}

struct BvhJoint {
  std::string name;  // "End Site" for end sites
  int parent = -1;   // index into BvhMotion::joints; -1 for a ROOT
  bool endSite = false;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::vector<BvhChannel> channels;
  int firstChannel = 0;  // column of channels[0] within a frame's values
};

struct BvhMotion {
  // Depth-first in file order, so a parent always comes before its children. End sites are
  // kept (their positions are the tips of hands, feet and head).
  std::vector<BvhJoint> joints;
  int channelCount = 0;  // values per frame
  int frameCount = 0;
  double frameTime = 0.0;      // seconds per frame
  std::vector<double> values;  // frameCount x channelCount, row-major

  // Joints that are not end sites (what the file's ROOT/JOINT keywords count).
  int jointCount() const;
  // Index of the joint with this name (end sites excluded), or -1.
  int findJoint(std::string_view name) const;
  const double* frame(int index) const { return values.data() + std::size_t(index) * channelCount; }
  double* frame(int index) { return values.data() + std::size_t(index) * channelCount; }

  // Builders for writers of new motions (the synthetic generator): add joints first, parent
  // before child, then resizeFrames(). Returns the new joint's index.
  int addJoint(std::string name, int parent, const Eigen::Vector3d& offset,
               std::vector<BvhChannel> channels);
  int addEndSite(int parent, const Eigen::Vector3d& offset);
  // Sets frameCount and sizes values (new values are zero).
  void resizeFrames(int count);
};

// Reads a BVH file. Throws FormatError("<file>: line N: <problem>") for a missing or
// malformed HIERARCHY/MOTION section, unknown channel names, a frame line whose value count
// differs from the channels, non-finite values, a Frames count the file cannot hold, or a
// file that ends before the last frame. `job` (optional) gets progress and may cancel.
BvhMotion readBvh(const std::filesystem::path& path, JobContext* job = nullptr);
// Same, from text already in memory; `sourceName` is used in error messages.
BvhMotion parseBvh(std::string_view text, const std::string& sourceName, JobContext* job = nullptr);

struct BvhWriteOptions {
  int decimals = 6;   // digits after the point for offsets and frame values; < 0: shortest exact
  bool crlf = false;  // Windows line ends, as Noitom Axis writes
};
std::string formatBvh(const BvhMotion& motion, const BvhWriteOptions& options = {});
// Writes atomically. Throws InvalidArgument when values do not match frameCount x channels.
void writeBvh(const std::filesystem::path& path, const BvhMotion& motion,
              const BvhWriteOptions& options = {});

struct BvhKinematicsOptions {
  // false: a position channel replaces that component of OFFSET (Noitom and most tools:
  // the root's Xposition is where the hips are). true: it is added to OFFSET.
  bool positionChannelsAddToOffset = false;
  double scale = 1.0;  // applied to all translations (e.g. 0.01 for centimetres to metres)
};

// World positions and orientations of every joint (end sites included) for one frame.
struct BvhPose {
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Quaterniond> rotations;
};
void computeBvhPose(const BvhMotion& motion, int frame, BvhPose& out,
                    const BvhKinematicsOptions& options = {});

// The joint's local rotation from its rotation channels in `frameValues` (a full frame row).
Eigen::Quaterniond bvhLocalRotation(const BvhJoint& joint, const double* frameValues);
// Writes `rotation` into the joint's three rotation channels (Euler angles in the joint's
// channel order, degrees, middle angle in [-90, 90]). Throws InvalidArgument unless the
// joint has exactly three rotation channels about three different axes.
void setBvhLocalRotation(const BvhJoint& joint, const Eigen::Quaterniond& rotation,
                         double* frameValues);

}  // namespace s4d
