#pragma once
// The performer's scripted motion as a continuous function of time: standing, two sync
// jumps at the start and two at the end, walking, a run, turns in place and a stair climb.
// It gives the body pose (SMPL joints 1..23), the planar pelvis path, the heading and the
// extra lift of a jump; the vertical placement on the scene is solved later from the mesh.

#include <vector>

#include <Eigen/Core>

#include "core/model/smpl_params.h"

namespace s4d::synth {

enum class Activity { Stand, Jump, Walk, Run, Turn, Stairs };
const char* activityName(Activity a);

struct MotionSegment {
  Activity activity = Activity::Stand;
  double t0 = 0, t1 = 0;  // seconds since the capture start
  Eigen::Vector2d from{0, 0}, to{0, 0};
  double heading0 = 0, heading1 = 0;  // radians about +z, 0 = facing +x
  double phase0 = 0;                  // gait phase at t0 (cycles)
  double cycleLength = 1.4;           // metres per gait cycle (walk/run/stairs)
};

struct PerformerState {
  SmplPose bodyPose{};  // [0..2] zero here; joints 1..23 filled
  Eigen::Vector2d pelvisXY{0, 0};
  double heading = 0;
  double lean = 0;  // forward tilt of the pelvis (radians)
  double lift = 0;  // metres above the feet-on-ground height (jump flight)
  Activity activity = Activity::Stand;
};

class PerformerScript {
 public:
  // The script for a capture of `seconds` (>= 5): jump blocks at both ends, the path in
  // between as far as time allows (cut legs end with a deceleration).
  static PerformerScript build(double seconds);

  PerformerState at(double t) const;
  const std::vector<MotionSegment>& segments() const { return segments_; }
  // Times of the apex of each jump (capture clock, seconds since start), in order.
  std::vector<double> jumpApexTimes() const;
  double duration() const { return duration_; }

 private:
  std::vector<MotionSegment> segments_;
  double duration_ = 0;
};

// World orientation of the SMPL root for a heading and lean, as axis-angle (pose[0..2]):
// SMPL's Y-up frame is turned Z-up, and its facing (+z) turned to the heading.
Eigen::Vector3d rootAxisAngle(double heading, double lean);

// Jump timing (seconds): crouch, flight, landing.
inline constexpr double kJumpCrouch = 0.25, kJumpFlight = 0.5, kJumpLand = 0.3;
inline constexpr double kGravity = 9.81;

}  // namespace s4d::synth
