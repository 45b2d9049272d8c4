// The scene layers follow the playhead on a generated sequence, without GL (placeholder
// view): the bodies, performer points, frustum and trajectory marker show the current LiDAR
// frame; the ground-truth body sits on the true pelvis; toggles and the layer panel stay in
// step; bad ground-truth files are FormatErrors naming the file.
#include <vtkCamera.h>
#include <vtkRenderer.h>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QSignalSpy>
#include <QTest>

#include "app/window/scene_layer_data.h"
#include "app/window/scene_layers_controller.h"
#include "core/base/error.h"
#include "core/npz/npz.h"
#include "core/pointcloud/scene_lod.h"
#include "core/project/project_paths.h"
#include "core/sequence/sequence.h"
#include "core/synth/generator.h"
#include "core/synth/synth_options.h"
#include "tests/support/test_support.h"
#include "widgets/layers/body_mesh_layer.h"
#include "widgets/layers/camera_frustum_layer.h"
#include "widgets/layers/human_points_layer.h"
#include "widgets/layers/point_cloud_layer.h"
#include "widgets/layers/scene_map_layer.h"
#include "widgets/layers/trajectory_layer.h"
#include "widgets/panels/layer_panel.h"
#include "widgets/viewport/viewport_widget.h"

using s4d::app::SceneLayerIds;

class SceneLayersPlayheadTest : public QObject {
  Q_OBJECT
 private:
  std::unique_ptr<s4d::test::TempDir> dir_;
  std::filesystem::path seqDir_;

 private slots:
  void initTestCase() {
    dir_ = std::make_unique<s4d::test::TempDir>("layers");
    s4d::NullJobContext job;
    seqDir_ = s4d::synth::generateCapture(s4d::synth::lightSynthOptions(6), dir_->path(), job)
                  .sequenceDir;
    QVERIFY(std::filesystem::is_directory(seqDir_ / "lidar_data"));
  }

  void layersFollowThePlayhead() {
    auto seq = s4d::Sequence::open(seqDir_);
    QWidget host;
    auto* vp = new s4d::ui::ViewportWidget(s4d::ui::ViewportWidget::Backend::Placeholder, &host);
    auto* panel = new s4d::ui::LayerPanel(&host);
    s4d::ui::PointCloudLayer lidar(vp->renderer(), "LiDAR frame");
    s4d::ui::TrajectoryLayer sensor(vp->renderer(), QColor(250, 200, 60));
    sensor.setTrajectory(seq->lidarTrajectory());
    s4d::app::SceneLayersController c(vp, panel, &lidar, &sensor);
    QSignalSpy loaded(&c, &s4d::app::SceneLayersController::dataLoaded);
    c.setSequence(seq);
    c.waitForIdle();
    QCOMPARE(loaded.count(), 1);
    const auto* data = c.data();
    QVERIFY(data);
    QVERIFY2(data->problems.empty(), data->problems.empty() ? "" : data->problems.front().c_str());
    QVERIFY(data->sceneLod);
    // The levels of detail are cached beside the project, not in the user's home.
    QCOMPARE(QString::fromStdString(data->sceneLod->cachePath.parent_path().string()),
             QString::fromStdString(
                 s4d::projectCacheDir(seq->layout().defaultProjectFile(), "lod").string()));
    QVERIFY(c.sceneMap()->level() >= 0);
    QVERIFY(c.sceneMap()->pointCount() <= 1'500'000);
    QVERIFY(!data->imu.empty());
    QVERIFY(!data->truth.empty());
    QVERIFY(sensor.hasScalars());  // coloured by speed
    QVERIFY(c.performerTrajectory()->hasScalars());
    QCOMPARE(c.performerTrajectory()->size(), seq->lidarFrameCount());

    const int n = static_cast<int>(seq->lidarFrameCount());
    const auto truthNpz =
        s4d::NpzReader(seqDir_ / "ground_truth" / "smpl_gt.npz").read("joints").toDoubles();
    for (int frame : {5, n / 2, n - 1}) {
      c.setFrame(frame);
      c.waitForIdle();
      QCOMPARE(c.imuBody()->frame(), frame);
      QCOMPARE(c.truthBody()->frame(), frame);
      QCOMPARE(c.humanPoints()->frame(), frame);
      QCOMPARE(c.humanPoints()->pointCount(),
               data->humanPoints[static_cast<std::size_t>(frame)].size());
      QCOMPARE(c.frustum()->frame(), frame);
      QCOMPARE(c.performerTrajectory()->currentIndex(), frame);
      // The true body is around the true pelvis of this frame (not of another one).
      const Eigen::Vector3d pelvis(truthNpz[72 * frame], truthNpz[72 * frame + 1],
                                   truthNpz[72 * frame + 2]);
      QVERIFY2((c.truthBody()->centroid() - pelvis).norm() < 0.3,
               qPrintable(QString::number((c.truthBody()->centroid() - pelvis).norm())));
    }
    QVERIFY(c.truthBody()->drawn());
    QVERIFY(!c.fittedBody()->drawn());  // no fitted motion yet
    QVERIFY(!panel->checkBox(SceneLayerIds::fittedBody)->isEnabled());

    // Panel toggles reach the layers, and the controller mirrors its state to the panel.
    panel->checkBox(SceneLayerIds::truthBody)->setChecked(false);
    QVERIFY(!c.truthBody()->drawn());
    QVERIFY(!c.layerVisible(SceneLayerIds::truthBody));
    c.setLayerVisible(SceneLayerIds::scene, false);
    QVERIFY(!c.sceneMap()->visible());
    QVERIFY(!panel->checkBox(SceneLayerIds::scene)->isChecked());
    c.setLidarColourBy(static_cast<int>(s4d::ui::PointCloudLayer::ColourBy::Ring));
    QCOMPARE(panel->colourByBox()->currentIndex(), 2);

    // Follow: the camera's focal point moves with the performer.
    c.setFollowPerformer(true);
    c.setFrame(10);
    c.waitForIdle();
    double f1[3];
    vp->renderer()->GetActiveCamera()->GetFocalPoint(f1);
    const auto& p10 = data->performerTrajectory[10].translation;
    QVERIFY((Eigen::Vector3d(f1[0], f1[1], f1[2]) - p10).norm() < 1e-6);
    c.setFrame(40);
    double f2[3];
    vp->renderer()->GetActiveCamera()->GetFocalPoint(f2);
    QVERIFY(
        (Eigen::Vector3d(f2[0], f2[1], f2[2]) - data->performerTrajectory[40].translation).norm() <
        1e-6);

    c.clear();
    QVERIFY(!c.data());
    QVERIFY(!c.imuBody()->drawn());
  }

  void badGroundTruthIsAFormatErrorNamingTheFile() {
    s4d::test::TempDir dir("gt");
    const auto r = s4d::test::runPython(
        "import numpy as np\n"
        "np.savez('" +
        (dir / "nan.npz").string() +
        "', poses=np.full((3,72), np.nan), trans=np.zeros((3,3)), betas=np.zeros(10))\n"
        "np.savez('" +
        (dir / "shape.npz").string() +
        "', poses=np.zeros((3,69)), trans=np.zeros((3,3)), betas=np.zeros(10))\n"
        "np.savez('" +
        (dir / "missing.npz").string() +
        "', poses=np.zeros((3,72)), betas=np.zeros(10))\n"
        "np.savez('" +
        (dir / "good.npz").string() +
        "', poses=np.arange(216.).reshape(3,72), trans=np.ones((3,3)), betas=np.arange(10.))\n");
    QVERIFY2(r.exitCode == 0, r.output.c_str());
    for (const char* name : {"nan.npz", "shape.npz", "missing.npz"}) {
      try {
        s4d::app::readGroundTruthMotion(dir / name);
        QFAIL(name);
      } catch (const s4d::FormatError& e) {
        QVERIFY2(std::string(e.what()).find(name) != std::string::npos, e.what());
      }
    }
    const s4d::SmplMotion m = s4d::app::readGroundTruthMotion(dir / "good.npz");
    QCOMPARE(m.poses.size(), std::size_t(3));
    QCOMPARE(m.poses[1][0], 72.0);
    QCOMPARE(m.trans[2].z(), 1.0);
    QCOMPARE(m.betas[9], 9.0);
    std::filesystem::resize_file(dir / "good.npz", 300);  // truncated
    QVERIFY_THROWS_EXCEPTION(s4d::FormatError, s4d::app::readGroundTruthMotion(dir / "good.npz"));
  }
};

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  SceneLayersPlayheadTest test;
  return QTest::qExec(&test, argc, argv);
}
#include "test_scene_layers_playhead.moc"
