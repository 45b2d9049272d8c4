#include "scene_layers_measure.h"

#include <vtkCamera.h>
#include <vtkRenderer.h>
#include <QElapsedTimer>
#include <QTest>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/base/job.h"
#include "core/body/lbs.h"
#include "core/body/procedural_body.h"
#include "core/model/point_cloud.h"
#include "core/pointcloud/ply.h"
#include "core/pointcloud/scene_lod.h"
#include "gl_test_view.h"
#include "widgets/layers/body_mesh_layer.h"
#include "widgets/layers/point_cloud_layer.h"
#include "widgets/layers/scene_map_layer.h"

namespace s4d::ui::testing {

void measureFrameStepAndSceneOpen() {
  View v;
  v.window.resize(1280, 800);
  v.vp->setGeometry(0, 0, 1280, 800);
  QVERIFY(QTest::qWaitForWindowExposed(&v.window));
  // A 130k-point frame (128 rings x 1024 columns) with intensity and ring, re-set per step.
  std::vector<s4d::PointCloud> frames(4);
  for (int f = 0; f < 4; ++f)
    for (int ring = 0; ring < 128; ++ring)
      for (int col = 0; col < 1024; ++col) {
        const double a = 2 * M_PI * col / 1024, r = 5.0 + 3.0 * std::sin(a * 3 + f * 0.1);
        frames[f].xyz.emplace_back(r * std::cos(a), r * std::sin(a), -1.5 + ring * 0.03);
        frames[f].intensity.push_back(static_cast<float>((col * 7 + ring) % 255));
        frames[f].ring.push_back(static_cast<std::uint16_t>(ring));
      }
  s4d::ui::PointCloudLayer lidar(v.vp->renderer(), "LiDAR");
  lidar.setColourBy(s4d::ui::PointCloudLayer::ColourBy::Intensity);
  s4d::ProceduralBodyOptions bodyOptions;
  const s4d::BodyModel model = s4d::makeProceduralBodyModel(bodyOptions);
  const s4d::ShapedBody shaped = s4d::shapeBody(model, {});
  s4d::ui::BodyMeshLayer body(v.vp->renderer(), "IMU", QColor(90, 160, 255));
  body.setTopology(model.faces(), model.vertexCount());
  v.lookDown(20);
  v.render();
  QElapsedTimer t;
  double update = 0, draw = 0, lbs = 0;
  const int steps = 20;
  for (int i = 0; i < steps; ++i) {
    s4d::SmplPose pose{};
    pose[0] = M_PI / 2;
    pose[3 * 16 + 2] = 0.05 * i;
    t.start();
    const auto frame = s4d::evaluateFrame(model, shaped, pose, Eigen::Vector3d(0.1 * i, 0, 0));
    lbs += t.nsecsElapsed() * 1e-6;
    t.start();
    lidar.setCloud(frames[i % 4], i);
    body.setVertices(frame.vertices, i);
    update += t.nsecsElapsed() * 1e-6;
    t.start();
    v.vp->requestRender();
    v.vp->grabImage();
    draw += t.nsecsElapsed() * 1e-6;
  }
  qInfo(
      "frame step (130k points + %d-vertex body): layer update %.1f ms, LBS (worker) %.1f ms, "
      "GL draw + read-back %.1f ms",
      model.vertexCount(), update / steps, lbs / steps, draw / steps);

  const std::size_t n = qEnvironmentVariableIsSet("S4D_MEASURE_POINTS")
                            ? qEnvironmentVariable("S4D_MEASURE_POINTS").toULongLong()
                            : 20'000'000;
  const std::filesystem::path dir = "/tmp/s4d_measure_scene";
  std::filesystem::create_directories(dir);
  const auto ply = dir / ("map_" + std::to_string(n) + ".ply");
  if (!std::filesystem::exists(ply)) {
    s4d::PointCloud map;
    map.xyz.reserve(n);
    std::uint64_t seed = 12345;
    auto rnd = [&seed] {
      seed = seed * 6364136223846793005ull + 1442695040888963407ull;
      return static_cast<float>((seed >> 40) * (1.0 / (1ull << 24)));
    };
    for (std::size_t i = 0; i < n; ++i) {  // a 200 m x 200 m terrain with walls
      const float x = rnd() * 200 - 100, y = rnd() * 200 - 100;
      const bool wall = i % 4 == 0;
      map.xyz.emplace_back(wall ? std::round(x / 20) * 20 : x, y,
                           wall ? rnd() * 4 : 0.3f * std::sin(x * 0.1f) * std::cos(y * 0.1f));
    }
    s4d::writePly(ply, map);
  }
  s4d::SceneLodOptions lodOptions;
  lodOptions.cacheDir = dir / "lod";
  s4d::NullJobContext job;
  t.start();
  s4d::openSceneLod(ply, lodOptions, job);  // builds the cache the first time
  const double build = t.nsecsElapsed() * 1e-9;
  t.start();
  auto lod = std::make_shared<s4d::SceneLod>(s4d::openSceneLod(ply, lodOptions, job));
  const double read = t.nsecsElapsed() * 1e-9;
  QVERIFY(lod->fromCache);
  t.start();
  s4d::ui::SceneMapLayer scene(v.vp->renderer());
  scene.setLod(lod);
  const double upload = t.nsecsElapsed() * 1e-9;
  t.start();
  v.vp->resetCamera();
  v.vp->grabImage();
  const double first = t.nsecsElapsed() * 1e-9;
  t.start();
  for (int i = 0; i < 5; ++i) {
    v.vp->renderer()->GetActiveCamera()->Azimuth(10);
    v.vp->requestRender();
    v.vp->grabImage();
  }
  const double orbit = t.nsecsElapsed() * 1e-6 / 5;
  qInfo(
      "scene map %zu points: LOD build/first open %.1f s; with cache: read %.2f s, level %d "
      "(%zu points) set %.2f s, first draw %.2f s -> interactive after %.2f s; orbit step %.0f "
      "ms",
      n, build, read, scene.level(), scene.pointCount(), upload, first, read + upload + first,
      orbit);
}

}  // namespace s4d::ui::testing
