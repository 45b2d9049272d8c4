#pragma once
// What the joint fit works on, filled by the caller (so the optimizer needs no files), and
// a loader that builds it from a SLOPER4D sequence folder.

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "core/base/job.h"
#include "core/body/body_model.h"
#include "core/fit/scene_index.h"
#include "core/model/smpl_params.h"

namespace s4d::fit {

struct FitFrame {
  double time = 0;                                           // seconds (LiDAR clock)
  SmplPose imuPose{};                                        // IMU pose mapped into the world
  Eigen::Vector3d imuTrans = Eigen::Vector3d::Zero();        // SMPL convention
  Eigen::Vector3d sensorPosition = Eigen::Vector3d::Zero();  // LiDAR origin (world)
  std::vector<Eigen::Vector3d> humanPoints;                  // empty: no data term
};

struct FitInput {
  std::shared_ptr<const BodyModel> model;
  std::array<double, 10> betas{};
  std::vector<FitFrame> frames;
  std::vector<std::int64_t> frameIds;       // labels frame_num (one per frame)
  std::shared_ptr<const SceneIndex> scene;  // null: no contact term

  // Throws InvalidArgument when the model is missing, a frame has NaNs or the ids do not
  // match the frames.
  void check() const;
};

struct FitInputLoadOptions {
  std::filesystem::path modelNpz;  // empty: the procedural body model (as the generator)
  double sceneMargin = 1.5;        // metres: scene-map points this close (horizontally)
                                   // to the IMU trajectory are kept for contact
  bool loadScene = true;
};

// Reads <seq>_labels.pkl (second_person pose, mocap_trans, beta, point_clouds, point_frame;
// first_person lidar_traj for the sensor positions) and the scene map
// lidar_data/<seq>_<N>frames.ply (never ground_truth/). Throws FormatError naming the
// file for missing or inconsistent input.
FitInput loadFitInput(const std::filesystem::path& sequenceDir, const FitInputLoadOptions& options,
                      JobContext& job);

// Scene-map points within `margin` (horizontal) of any of `centres`.
std::vector<Eigen::Vector3f> scenePointsNear(const std::vector<Eigen::Vector3f>& points,
                                             const std::vector<Eigen::Vector3d>& centres,
                                             double margin);

}  // namespace s4d::fit
