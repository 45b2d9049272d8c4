#include "core/calib/calibration_session.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/calib/stored_calibration.h"
#include "core/points/ground_plane.h"
#include "core/project/annotation_commands.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"

namespace s4d::calib {
namespace {

using nlohmann::json;
namespace ak = annotation_kinds;

std::optional<json> parseObject(const std::string& text) {
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return std::nullopt;
  return j;
}

// `count` finite numbers of j[name] into out; false when absent or not that shape.
bool readNumbers(const json& j, const char* name, std::size_t count, double* out) {
  if (!j.contains(name) || !j[name].is_array() || j[name].size() != count) return false;
  for (std::size_t i = 0; i < count; ++i) {
    if (!j[name][i].is_number()) return false;
    out[i] = j[name][i].get<double>();
    if (!std::isfinite(out[i])) return false;
  }
  return true;
}

double numberOr(const json& j, const char* name, double fallback) {
  return j.contains(name) && j[name].is_number() ? j[name].get<double>() : fallback;
}

void requirePair(int videoFrame, int lidarFrame, const Eigen::Vector2d& pixel,
                 const Eigen::Vector3d& point) {
  if (videoFrame < 0 || lidarFrame < 0)
    throw InvalidArgument("calibration pair: the video and LiDAR frames must be >= 0");
  if (!pixel.allFinite()) throw InvalidArgument("calibration pair: the pixel is not finite");
  if (!point.allFinite()) throw InvalidArgument("calibration pair: the 3D point is not finite");
}

long keyNumber(const std::string& key) {
  char* end = nullptr;
  const long n = std::strtol(key.c_str(), &end, 10);
  return end && *end == '\0' && !key.empty() ? n : -1;
}

}  // namespace

const char* methodName(PnpMethod method) {
  return method == PnpMethod::RansacLm ? "ransac+lm" : "epnp+lm";
}

const PnpResidual* CalibSolve::residualOf(const std::string& key) const {
  for (std::size_t i = 0; i < keys.size() && i < result.residuals.size(); ++i)
    if (keys[i] == key) return &result.residuals[i];
  return nullptr;
}

int referenceFrameOf(const std::vector<CalibPair>& pairs) {
  std::map<int, int> counts;
  for (const CalibPair& p : pairs) ++counts[p.lidarFrame];
  int best = 0, bestCount = 0;
  for (const auto& [frame, count] : counts)  // ascending frames: the lowest wins a tie
    if (count > bestCount) best = frame, bestCount = count;
  return best;
}

std::vector<Correspondence> solveInputs(const std::vector<CalibPair>& pairs,
                                        const Trajectory& trajectory, int referenceFrame) {
  auto poseOf = [&trajectory](int frame) {
    if (frame < 0 || frame >= static_cast<int>(trajectory.size()))
      throw InvalidArgument("calibration: LiDAR frame " + std::to_string(frame) +
                            " has no trajectory pose (" + std::to_string(trajectory.size()) +
                            " poses)");
    return trajectory[static_cast<std::size_t>(frame)].isometry();
  };
  const Eigen::Isometry3d reference = poseOf(referenceFrame);
  std::vector<Correspondence> out;
  out.reserve(pairs.size());
  for (const CalibPair& p : pairs) {
    Correspondence c{p.pixel, p.point};
    // The same point seen from the reference frame's sensor pose.
    if (p.lidarFrame != referenceFrame)
      c.world = reference * (poseOf(p.lidarFrame).inverse() * p.point);
    out.push_back(c);
  }
  return out;
}

ImuAlignment alignImuToPerformer(const std::vector<std::optional<Eigen::Vector3d>>& imu,
                                 const std::vector<std::optional<Eigen::Vector3d>>& lidar,
                                 const ImuAlignmentOptions& options) {
  std::vector<Eigen::Vector3d> a, b;
  for (std::size_t i = 0; i < imu.size() && i < lidar.size(); ++i) {
    if (!imu[i] || !lidar[i]) continue;
    a.push_back(*imu[i]);
    b.push_back(*lidar[i]);
  }
  return alignImuToWorld(a, b, options);
}

std::string pairValueJson(const CalibPair& p) {
  return json{{"frame", p.videoFrame},
              {"lidar_frame", p.lidarFrame},
              {"pixel", {p.pixel.x(), p.pixel.y()}},
              {"point", {p.point.x(), p.point.y(), p.point.z()}}}
      .dump();
}

std::optional<CalibPair> parsePairValue(const std::string& key, const std::string& text) {
  const auto j = parseObject(text);
  if (!j) return std::nullopt;
  CalibPair p;
  p.key = key;
  if (!readNumbers(*j, "pixel", 2, p.pixel.data()) || !readNumbers(*j, "point", 3, p.point.data()))
    return std::nullopt;
  if (!j->contains("frame") || !(*j)["frame"].is_number_integer()) return std::nullopt;
  p.videoFrame = (*j)["frame"].get<int>();
  // Pairs stored without the LiDAR frame (other tools) count as picked on frame 0.
  p.lidarFrame = j->contains("lidar_frame") && (*j)["lidar_frame"].is_number_integer()
                     ? (*j)["lidar_frame"].get<int>()
                     : 0;
  if (p.videoFrame < 0 || p.lidarFrame < 0) return std::nullopt;
  return p;
}

std::optional<StoredExtrinsics> parseExtrinsicsValue(const std::string& text) {
  const auto j = parseObject(text);
  if (!j) return std::nullopt;
  double m[16];
  if (!readNumbers(*j, "matrix", 16, m)) return std::nullopt;
  StoredExtrinsics e;
  for (int i = 0; i < 16; ++i) e.lidarToCamera(i / 4, i % 4) = m[i];
  e.pairs = static_cast<int>(numberOr(*j, "pairs", 0));
  e.inliers = static_cast<int>(numberOr(*j, "inliers", 0));
  e.inlierRmsPx = numberOr(*j, "inlier_rms_px", 0);
  return e;
}

std::optional<StoredGround> parseGroundValue(const std::string& text) {
  const auto j = parseObject(text);
  if (!j) return std::nullopt;
  StoredGround g;
  if (!readNumbers(*j, "normal", 3, g.normal.data()) || !j->contains("d") || !(*j)["d"].is_number())
    return std::nullopt;
  g.d = (*j)["d"].get<double>();
  if (!std::isfinite(g.d) || !(g.normal.norm() > 0)) return std::nullopt;
  g.tiltDeg = numberOr(*j, "tilt_deg", 0);
  g.inlierRms = numberOr(*j, "inlier_rms", 0);
  g.inliers = static_cast<int>(numberOr(*j, "inliers", 0));
  return g;
}

std::optional<StoredImuWorld> parseImuWorldValue(const std::string& text) {
  const auto j = parseObject(text);
  if (!j) return std::nullopt;
  double m[9];
  if (!readNumbers(*j, "matrix", 9, m)) return std::nullopt;
  StoredImuWorld w;
  for (int i = 0; i < 9; ++i) w.rotation(i / 3, i % 3) = m[i];
  readNumbers(*j, "translation", 3, w.translation.data());
  w.yawDeg = numberOr(*j, "yaw_deg", 0);
  w.rmsXY = numberOr(*j, "rms_xy", 0);
  w.samples = static_cast<int>(numberOr(*j, "samples", 0));
  return w;
}

CalibrationSession::CalibrationSession(ProjectStore& store, Push push)
    : store_(store), push_(std::move(push)) {
  reload();
}

CalibrationSession::~CalibrationSession() = default;

void CalibrationSession::reload() {
  pairs_.clear();
  unreadable_ = 0;
  for (const AnnotationEntry& e : store_.list(ak::kCorrespondence)) {
    if (auto p = parsePairValue(e.key, e.value))
      pairs_.push_back(std::move(*p));
    else
      ++unreadable_;
  }
  std::sort(pairs_.begin(), pairs_.end(), [](const CalibPair& a, const CalibPair& b) {
    const long na = keyNumber(a.key), nb = keyNumber(b.key);
    return na != nb ? na < nb : a.key < b.key;
  });
  const auto e = store_.get(ak::kExtrinsics, kExtrinsicsKey);
  extrinsics_ = e ? parseExtrinsicsValue(*e) : std::nullopt;
  const auto g = store_.get(ak::kGroundPlane, kGroundKey);
  ground_ = g ? parseGroundValue(*g) : std::nullopt;
  const auto w = store_.get(ak::kImuToWorld, kImuWorldKey);
  imuWorld_ = w ? parseImuWorldValue(*w) : std::nullopt;
}

const CalibPair* CalibrationSession::find(const std::string& key) const {
  for (const CalibPair& p : pairs_)
    if (p.key == key) return &p;
  return nullptr;
}

void CalibrationSession::push(std::unique_ptr<Command> command) {
  push_(std::move(command));
  reload();
}

std::string CalibrationSession::freeKey() const {
  long next = 1;
  for (const AnnotationEntry& e : store_.list(ak::kCorrespondence))
    next = std::max(next, keyNumber(e.key) + 1);
  return std::to_string(next);
}

std::string CalibrationSession::addPair(int videoFrame, int lidarFrame,
                                        const Eigen::Vector2d& pixel,
                                        const Eigen::Vector3d& point) {
  requirePair(videoFrame, lidarFrame, pixel, point);
  CalibPair p{freeKey(), videoFrame, lidarFrame, pixel, point};
  push(std::make_unique<SetAnnotationCommand>(ak::kCorrespondence, p.key, pairValueJson(p),
                                              "Add calibration pair " + p.key));
  return p.key;
}

void CalibrationSession::replacePair(const std::string& key, int videoFrame, int lidarFrame,
                                     const Eigen::Vector2d& pixel, const Eigen::Vector3d& point) {
  if (!find(key)) throw InvalidArgument("calibration: no pair " + key);
  requirePair(videoFrame, lidarFrame, pixel, point);
  CalibPair p{key, videoFrame, lidarFrame, pixel, point};
  push(std::make_unique<SetAnnotationCommand>(ak::kCorrespondence, key, pairValueJson(p),
                                              "Re-pick calibration pair " + key));
}

void CalibrationSession::deletePair(const std::string& key) {
  if (!find(key)) throw InvalidArgument("calibration: no pair " + key);
  push(std::make_unique<SetAnnotationCommand>(ak::kCorrespondence, key, std::nullopt,
                                              "Delete calibration pair " + key));
}

CalibSolve CalibrationSession::solve(const CameraIntrinsics& camera, const Trajectory& trajectory,
                                     PnpMethod method, PnpOptions options) const {
  if (pairs_.empty()) throw DegenerateInput("PnP: no calibration pairs picked yet");
  CalibSolve s;
  s.method = method;
  s.referenceFrame = referenceFrameOf(pairs_);
  const std::vector<Correspondence> inputs = solveInputs(pairs_, trajectory, s.referenceFrame);
  for (const CalibPair& p : pairs_) s.keys.push_back(p.key);
  options.useRansac = method == PnpMethod::RansacLm;
  s.result = solveLidarToCamera(
      inputs, camera, trajectory[static_cast<std::size_t>(s.referenceFrame)].isometry(), options);
  return s;
}

void CalibrationSession::storeExtrinsics(const CalibSolve& s) {
  const Eigen::Matrix4d m = s.result.lidarToCamera.matrix();
  json matrix = json::array();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) matrix.push_back(m(r, c));
  const json value{{"matrix", matrix},
                   {"pairs", s.keys.size()},
                   {"inliers", s.result.inlierCount},
                   {"inlier_rms_px", s.result.inlierRmsPx},
                   {"method", methodName(s.method)},
                   {"reference_lidar_frame", s.referenceFrame}};
  push(std::make_unique<SetAnnotationCommand>(ak::kExtrinsics, kExtrinsicsKey, value.dump(),
                                              "Solve camera extrinsics (PnP)"));
}

void CalibrationSession::storeGround(const points::GroundPlane& g) {
  json rwl = json::array();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) rwl.push_back(g.rotation(r, c));
  const json value{{"normal", {g.normal.x(), g.normal.y(), g.normal.z()}},
                   {"d", g.offset},
                   {"height", g.height},
                   {"tilt_deg", g.tiltDeg},
                   {"inliers", g.inliers.size()},
                   {"inlier_rms", g.inlierRms},
                   {"R_WL", rwl}};
  push(std::make_unique<SetAnnotationCommand>(ak::kGroundPlane, kGroundKey, value.dump(),
                                              "Fit the ground plane"));
}

void CalibrationSession::setGroundHeight(double height) {
  if (!std::isfinite(height)) throw InvalidArgument("ground plane: the height is not finite");
  const auto stored = store_.get(ak::kGroundPlane, kGroundKey);
  auto j = stored ? parseObject(*stored) : std::nullopt;
  if (!j || !ground_) throw InvalidArgument("ground plane: none stored yet; fit it first");
  (*j)["d"] = -height;
  (*j)["height"] = height;
  push(std::make_unique<SetAnnotationCommand>(ak::kGroundPlane, kGroundKey, j->dump(),
                                              "Edit the ground height"));
}

void CalibrationSession::storeImuWorld(const ImuAlignment& a, int samples) {
  json matrix = json::array();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) matrix.push_back(a.rotation(r, c));
  const json value{{"matrix", matrix},
                   {"yaw_deg", a.yawRad * 180.0 / M_PI},
                   {"translation", {a.translation.x(), a.translation.y(), a.translation.z()}},
                   {"rms_xy", a.rmsErrorXY},
                   {"samples", samples}};
  push(std::make_unique<SetAnnotationCommand>(ak::kImuToWorld, kImuWorldKey, value.dump(),
                                              "Align the IMU to the world"));
}

}  // namespace s4d::calib
