// applyProjectCalibration: the project's calib.intrinsics / calib.extrinsics replace the
// dataset's where stored, keep them where not, and malformed entries name the project file.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/export/export_inputs.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"
#include "test_support.h"

namespace s4d {
namespace {

namespace ak = annotation_kinds;

TEST(ProjectCalibration, StoredValuesReplaceTheDatasetsAndAbsentOnesStay) {
  test::TempDir dir("projcalib");
  ProjectStore store(dir.path() / "p.s4dproj");
  CameraIntrinsics dataset;
  dataset.fx = 900;
  dataset.fy = 901;
  dataset.cx = 640;
  dataset.cy = 360;
  dataset.width = 1280;
  dataset.height = 720;
  dataset.dist = {0.1, -0.2, 0.001, 0.002, 0.05};
  std::optional<CameraIntrinsics> camera = dataset;
  Eigen::Matrix4d l2c = Eigen::Matrix4d::Identity();
  l2c(0, 3) = 0.3;
  applyProjectCalibration(store, camera, l2c);  // nothing stored: unchanged
  EXPECT_EQ(camera->fx, 900);
  EXPECT_EQ(l2c(0, 3), 0.3);

  store.put(ak::kIntrinsics, "camera",
            R"({"fx": 1000, "fy": 1002, "cx": 650.5, "cy": 355, "dist": [0, 0, 0, 0, 0]})");
  std::vector<double> m(16, 0.0);
  m[0] = m[5] = m[10] = m[15] = 1;
  m[3] = -0.1;  // row-major: translation x
  m[11] = 0.25;
  store.put(ak::kExtrinsics, "lidar2cam", nlohmann::json{{"matrix", m}}.dump());
  applyProjectCalibration(store, camera, l2c);
  EXPECT_EQ(camera->fx, 1000);
  EXPECT_EQ(camera->cx, 650.5);
  EXPECT_EQ(camera->width, 1280);  // not stored: the dataset's
  EXPECT_EQ(camera->dist[0], 0.0);
  EXPECT_EQ(l2c(0, 3), -0.1);
  EXPECT_EQ(l2c(2, 3), 0.25);
  // A point 10 m ahead of the LiDAR, projected with the stored camera: closed form.
  const Eigen::Vector4d pc = l2c * Eigen::Vector4d(0, 0, 10, 1);
  const auto uv = projectCameraPoint(*camera, pc.head<3>());
  ASSERT_TRUE(uv.has_value());
  EXPECT_NEAR(uv->x(), 1000 * (-0.1 / 10.25) + 650.5, 1e-9);
  EXPECT_NEAR(uv->y(), 355.0, 1e-9);

  // Without a dataset camera the stored one is taken whole.
  std::optional<CameraIntrinsics> none;
  applyProjectCalibration(store, none, l2c);
  ASSERT_TRUE(none.has_value());
  EXPECT_EQ(none->fy, 1002);
}

TEST(ProjectCalibration, MalformedEntriesNameTheProject) {
  test::TempDir dir("projcalibbad");
  const auto file = dir.path() / "bad.s4dproj";
  ProjectStore store(file);
  std::optional<CameraIntrinsics> camera;
  Eigen::Matrix4d l2c = Eigen::Matrix4d::Identity();
  store.put(ak::kExtrinsics, "lidar2cam", R"({"matrix": [1, 2, 3]})");
  try {
    applyProjectCalibration(store, camera, l2c);
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.s4dproj"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("16 numbers"), std::string::npos) << e.what();
  }
  store.erase(ak::kExtrinsics, "lidar2cam");
  store.put(ak::kIntrinsics, "camera", R"({"fx": 1000})");
  EXPECT_THROW(applyProjectCalibration(store, camera, l2c), FormatError);
}

}  // namespace
}  // namespace s4d
