#include "core/synth/performer_script.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace s4d::synth {
namespace {

constexpr double kBlendTime = 0.3;  // pose cross-fade after a segment boundary
constexpr double kRampTime = 0.4;   // acceleration at both ends of a leg
constexpr double kJumpDuration = kJumpCrouch + kJumpFlight + kJumpLand;

struct Gait {
  double speed, cycleLength, hip, hipBias, knee, kneeBias, arm, elbow, lean;
};
Gait gaitOf(Activity a) {
  switch (a) {
    case Activity::Walk:
      return {1.3, 1.4, 0.40, 0.0, 0.65, 0.10, 0.35, 0.35, 0.05};
    case Activity::Run:
      return {3.2, 2.4, 0.70, -0.1, 1.30, 0.35, 0.60, 1.30, 0.20};
    case Activity::Stairs:
      return {0.55, 0.6, 0.45, -0.30, 0.95, 0.25, 0.25, 0.40, 0.15};
    case Activity::Turn:
      return {0.0, 1.0, 0.15, 0.0, 0.35, 0.05, 0.10, 0.25, 0.02};
    default:
      return {0.0, 1.0, 0.0, 0.0, 0.0, 0.05, 0.0, 0.20, 0.0};
  }
}

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

void setJoint(SmplPose& p, int j, const Eigen::Vector3d& aa) {
  for (int k = 0; k < 3; ++k) p[3 * j + k] = aa[k];
}
Eigen::Vector3d toAxisAngle(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.axis() * aa.angle();
}
Eigen::Matrix3d rot(double angle, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

// Arms hang in an A-pose and swing fore/aft (negative x swing = forward).
void setArms(SmplPose& p, double swingLeft, double swingRight, double elbow) {
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(),
                        Z = Eigen::Vector3d::UnitZ();
  setJoint(p, 16, toAxisAngle(rot(swingLeft, X) * rot(-1.25, Z)));
  setJoint(p, 17, toAxisAngle(rot(swingRight, X) * rot(1.25, Z)));
  setJoint(p, 18, -elbow * Y);
  setJoint(p, 19, elbow * Y);
}

// Legs by hip flexion (negative x = forward), knee and ankle flexion (positive x).
void setLegs(SmplPose& p, double hipL, double hipR, double kneeL, double kneeR, double ankleL,
             double ankleR) {
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX();
  setJoint(p, 1, hipL * X);
  setJoint(p, 2, hipR * X);
  setJoint(p, 4, kneeL * X);
  setJoint(p, 5, kneeR * X);
  setJoint(p, 7, ankleL * X);
  setJoint(p, 8, ankleR * X);
}

void gaitPose(const Gait& g, double phaseCycles, SmplPose& p, double& lean) {
  const double a = 2 * M_PI * phaseCycles;
  const double s = std::sin(a), c = std::cos(a);
  // Left leg swings forward while cos > 0; the knee flexes most mid-swing.
  const double swingL = std::pow(std::max(0.0, c), 2), swingR = std::pow(std::max(0.0, -c), 2);
  setLegs(p, g.hipBias - g.hip * s, g.hipBias + g.hip * s, g.kneeBias + g.knee * swingL,
          g.kneeBias + g.knee * swingR, -0.15 * s, 0.15 * s);
  setArms(p, g.arm * s, -g.arm * s, g.elbow);
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY();
  setJoint(p, 3, 0.05 * s * Y + 0.3 * g.lean * X);  // counter-rotation of the torso
  setJoint(p, 6, 0.03 * s * Y);
  setJoint(p, 12, -0.2 * g.lean * X);  // keep the gaze level when leaning
  lean = g.lean;
}

void jumpPose(double u, SmplPose& p, double& lean, double& lift) {
  double crouch = 0, armSwing = 0;
  lift = 0;
  if (u < kJumpCrouch) {
    crouch = std::sin(M_PI * u / kJumpCrouch);
    armSwing = 0.7 * crouch;  // arms back while crouching
  } else if (u < kJumpCrouch + kJumpFlight) {
    const double tau = u - kJumpCrouch;
    lift = 0.5 * kGravity * tau * (kJumpFlight - tau);
    crouch = 0.12;
    armSwing = -0.9 * std::sin(M_PI * tau / kJumpFlight);
  } else {
    crouch = 0.9 * std::sin(M_PI * std::min(1.0, (u - kJumpCrouch - kJumpFlight) / kJumpLand));
  }
  setLegs(p, -1.0 * crouch, -1.0 * crouch, 1.6 * crouch, 1.6 * crouch, -0.5 * crouch,
          -0.5 * crouch);
  setArms(p, armSwing, armSwing, 0.3 + 0.3 * crouch);
  lean = 0.45 * crouch;
}

double legDistance(const MotionSegment& s, double tau, double length) {
  const double T = s.t1 - s.t0;
  if (T <= 0 || length <= 0) return 0;
  const double r = std::min(kRampTime, T / 3), v = length / (T - r);
  tau = std::clamp(tau, 0.0, T);
  if (tau < r) return 0.5 * v / r * tau * tau;
  if (tau < T - r) return v * (tau - r / 2);
  return length - 0.5 * v / r * (T - tau) * (T - tau);
}

bool moving(Activity a) {
  return a == Activity::Walk || a == Activity::Run || a == Activity::Stairs;
}

struct Sample {
  SmplPose pose{};
  double lean = 0, lift = 0;
};

// Pose of one segment at time t (t may lie past its end: the pose then holds).
Sample segmentPose(const MotionSegment& s, double t) {
  Sample out;
  const double tau = t - s.t0;
  const Gait g = gaitOf(s.activity);
  if (s.activity == Activity::Jump) {
    jumpPose(std::clamp(tau, 0.0, kJumpDuration), out.pose, out.lean, out.lift);
  } else if (moving(s.activity)) {
    const double length = (s.to - s.from).norm();
    gaitPose(g, s.phase0 + legDistance(s, tau, length) / s.cycleLength, out.pose, out.lean);
  } else if (s.activity == Activity::Turn) {
    gaitPose(g, s.phase0 + std::max(0.0, tau), out.pose, out.lean);
  } else {
    gaitPose(g, s.phase0, out.pose, out.lean);
  }
  return out;
}

double phaseAtEnd(const MotionSegment& s) {
  if (moving(s.activity)) return s.phase0 + (s.to - s.from).norm() / s.cycleLength;
  if (s.activity == Activity::Turn) return s.phase0 + (s.t1 - s.t0);
  return s.phase0;
}

double wrapAngle(double a) {
  return std::remainder(a, 2 * M_PI);
}

class Builder {
 public:
  Builder(Eigen::Vector2d start, double heading) : pos_(start), heading_(heading) {}
  void add(Activity a, double duration, Eigen::Vector2d to, double heading1) {
    MotionSegment s;
    s.activity = a;
    s.t0 = t_;
    s.t1 = t_ + duration;
    s.from = pos_;
    s.to = to;
    s.heading0 = heading_;
    s.heading1 = heading1;
    s.phase0 = segs_.empty() ? 0.0 : phaseAtEnd(segs_.back());
    s.cycleLength = gaitOf(a).cycleLength;
    segs_.push_back(s);
    t_ = s.t1;
    pos_ = to;
    heading_ = heading1;
  }
  void stand(double d) {
    if (d > 1e-9) add(Activity::Stand, d, pos_, heading_);
  }
  void jump() { add(Activity::Jump, kJumpDuration, pos_, heading_); }
  // A leg (with a turn in place first when the direction changes), cut at `until`.
  void leg(Activity a, Eigen::Vector2d to, double until) {
    const Eigen::Vector2d d = to - pos_;
    if (d.norm() < 1e-6 || t_ >= until) return;
    const double h = std::atan2(d.y(), d.x());
    const double dh = wrapAngle(h - heading_);
    if (std::abs(dh) > 0.05) {
      const double turnTime = std::max(0.8, std::abs(dh) / 1.6);
      if (t_ + turnTime > until) return;
      add(Activity::Turn, turnTime, pos_, heading_ + dh);
    }
    const double speed = gaitOf(a).speed, length = d.norm();
    double T = length / speed + kRampTime;
    Eigen::Vector2d end = to;
    if (t_ + T > until) {  // cut: a shorter leg that still ends at rest
      T = until - t_;
      const double r = std::min(kRampTime, T / 3), cut = speed * (T - r);
      if (T < 0.8 || cut < 0.2) return;
      end = pos_ + d.normalized() * std::min(cut, length);
    }
    add(a, T, end, heading_);
  }
  double time() const { return t_; }
  std::vector<MotionSegment> take() { return std::move(segs_); }

 private:
  std::vector<MotionSegment> segs_;
  Eigen::Vector2d pos_;
  double heading_;
  double t_ = 0;
};

}  // namespace

const char* activityName(Activity a) {
  switch (a) {
    case Activity::Stand:
      return "stand";
    case Activity::Jump:
      return "jump";
    case Activity::Walk:
      return "walk";
    case Activity::Run:
      return "run";
    case Activity::Turn:
      return "turn";
    case Activity::Stairs:
      return "stairs";
  }
  return "?";
}

Eigen::Vector3d rootAxisAngle(double heading, double lean) {
  // SMPL faces +z (Y up). Rx(90 deg) makes it Z-up facing -y; Rz(heading + 90 deg) then
  // turns the facing to the heading. The lean tilts the pelvis forward (SMPL +x).
  const Eigen::Matrix3d r = rot(heading + M_PI / 2, Eigen::Vector3d::UnitZ()) *
                            rot(M_PI / 2, Eigen::Vector3d::UnitX()) *
                            rot(lean, Eigen::Vector3d::UnitX());
  return toAxisAngle(r);
}

PerformerScript PerformerScript::build(double seconds) {
  PerformerScript script;
  // Quiet standing around the jump pairs. The first one is longer so that every stream
  // (the video starts a little after the LiDAR) sees the first jump whole, from the crouch.
  const double pad = std::clamp((seconds - 4 * kJumpDuration) / 4, 0.0, 0.3);
  const double firstPad = 2 * pad;
  const double middleEnd = seconds - 2 * kJumpDuration - 2 * pad;
  // A short run, then the stairs early, so that a default 20 s capture (and the 16 s demo)
  // has every activity and ends near the level the scanner follows on, which then sees the
  // closing jumps (longer captures run down the ramp and around the scene).
  Builder b(Eigen::Vector2d(2.5, 5.0), 0.0);
  b.stand(firstPad);
  b.jump();
  b.jump();
  b.stand(pad);
  using V = Eigen::Vector2d;
  const struct {
    Activity a;
    V to;
  } path[] = {
      {Activity::Run, V(6.5, 5)},    {Activity::Walk, V(6.5, 7)},
      {Activity::Walk, V(7.35, 7)},  {Activity::Stairs, V(10.25, 7)},
      {Activity::Walk, V(12.8, 7)},  {Activity::Run, V(19.5, 7)},
      {Activity::Walk, V(20.5, 7)},  {Activity::Walk, V(20.5, 3)},
      {Activity::Run, V(9.0, 3)},    {Activity::Walk, V(3.0, 3)},
      {Activity::Walk, V(3.0, 1.5)}, {Activity::Walk, V(-2.0, 1.5)},
      {Activity::Walk, V(-2.0, 5)},  {Activity::Walk, V(2.5, 5)},
  };
  for (const auto& p : path) b.leg(p.a, p.to, middleEnd);
  b.stand(middleEnd - b.time());
  b.stand(pad);
  b.jump();
  b.jump();
  b.stand(seconds - b.time());
  script.segments_ = b.take();
  script.duration_ = seconds;
  return script;
}

PerformerState PerformerScript::at(double t) const {
  PerformerState st;
  if (segments_.empty()) return st;
  auto it = std::upper_bound(segments_.begin(), segments_.end(), t,
                             [](double v, const MotionSegment& s) { return v < s.t1; });
  if (it == segments_.end()) --it;
  const MotionSegment& s = *it;
  const double tau = std::clamp(t - s.t0, 0.0, s.t1 - s.t0);
  st.activity = s.activity;
  if (moving(s.activity)) {
    const double length = (s.to - s.from).norm();
    const double d = legDistance(s, tau, length);
    st.pelvisXY = length > 0 ? Eigen::Vector2d(s.from + (s.to - s.from) * (d / length)) : s.from;
  } else {
    st.pelvisXY = s.from;
  }
  st.heading = s.heading0 + (s.heading1 - s.heading0) * smoothstep(tau / (s.t1 - s.t0));
  Sample cur = segmentPose(s, t);
  if (it != segments_.begin() && tau < kBlendTime) {
    const Sample prev = segmentPose(*(it - 1), t);
    const double w = smoothstep(tau / kBlendTime);
    for (int k = 3; k < 72; ++k) cur.pose[k] = (1 - w) * prev.pose[k] + w * cur.pose[k];
    cur.lean = (1 - w) * prev.lean + w * cur.lean;
  }
  st.bodyPose = cur.pose;
  st.lean = cur.lean;
  st.lift = cur.lift;
  return st;
}

std::vector<double> PerformerScript::jumpApexTimes() const {
  std::vector<double> out;
  for (const auto& s : segments_)
    if (s.activity == Activity::Jump) out.push_back(s.t0 + kJumpCrouch + kJumpFlight / 2);
  return out;
}

}  // namespace s4d::synth
