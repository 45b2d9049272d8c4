// applyStoredCalibration: the project's calib.intrinsics / calib.extrinsics replace the
// dataset's where stored, keep them where not, and malformed entries name the project file.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/calib/stored_calibration.h"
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
  calib::applyStoredCalibration(store, camera, l2c);  // nothing stored: unchanged
  EXPECT_EQ(camera->fx, 900);
  EXPECT_EQ(l2c(0, 3), 0.3);

  store.put(ak::kIntrinsics, "camera",
            R"({"fx": 1000, "fy": 1002, "cx": 650.5, "cy": 355, "dist": [0, 0, 0, 0, 0]})");
  std::vector<double> m(16, 0.0);
  m[0] = m[5] = m[10] = m[15] = 1;
  m[3] = -0.1;  // row-major: translation x
  m[11] = 0.25;
  store.put(ak::kExtrinsics, "lidar2cam", nlohmann::json{{"matrix", m}}.dump());
  calib::applyStoredCalibration(store, camera, l2c);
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
  calib::applyStoredCalibration(store, none, l2c);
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
    calib::applyStoredCalibration(store, camera, l2c);
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.s4dproj"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("16 numbers"), std::string::npos) << e.what();
  }
  store.erase(ak::kExtrinsics, "lidar2cam");
  store.put(ak::kIntrinsics, "camera", R"({"fx": 1000})");
  EXPECT_THROW(calib::applyStoredCalibration(store, camera, l2c), FormatError);
}

TEST(ProjectCalibration, IntrinsicsWrittenAreReadBackAndNonFiniteOnesAreRefused) {
  CameraIntrinsics c;
  c.fx = 910.5;
  c.fy = 911.25;
  c.cx = 639.5;
  c.cy = 359.75;
  c.width = 1280;
  c.height = 720;
  c.dist = {0.11, -0.2, 0.001, 0.002, 0.03};
  const auto back = calib::parseIntrinsicsValue(calib::intrinsicsValueJson(c));
  ASSERT_TRUE(back);
  EXPECT_EQ(back->fx, c.fx);
  EXPECT_EQ(back->fy, c.fy);
  EXPECT_EQ(back->cx, c.cx);
  EXPECT_EQ(back->cy, c.cy);
  EXPECT_EQ(back->width, c.width);
  EXPECT_EQ(back->height, c.height);
  EXPECT_EQ(back->dist, c.dist);
  EXPECT_FALSE(calib::parseIntrinsicsValue(R"({"fx": 1, "fy": 1, "cx": 1})"));
  EXPECT_FALSE(calib::parseIntrinsicsValue(R"({"fx": 1, "fy": 1, "cx": 1, "cy": "a"})"));
  EXPECT_FALSE(calib::parseIntrinsicsValue(R"({"fx": 1, "fy": 1, "cx": 1, "cy": 1, "dist": [1]})"));
  EXPECT_FALSE(calib::parseIntrinsicsValue("[1, 2]"));
}

TEST(ProjectCalibration, StoredExtrinsicsAreReadByTheOneReader) {
  test::TempDir dir("projcalibext");
  ProjectStore store(dir.path() / "p.s4dproj");
  EXPECT_FALSE(calib::readStoredExtrinsics(store));
  std::string matrix = "[";
  for (int i = 0; i < 16; ++i) matrix += std::to_string(i + 1) + (i < 15 ? "," : "]");
  store.put(ak::kExtrinsics, calib::kExtrinsicsKey, R"({"matrix": )" + matrix + R"(, "pairs": 8})");
  const auto e = calib::readStoredExtrinsics(store);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->lidarToCamera(0, 1), 2);  // row-major
  EXPECT_EQ(e->lidarToCamera(1, 0), 5);
  EXPECT_EQ(e->pairs, 8);
}

}  // namespace
}  // namespace s4d
