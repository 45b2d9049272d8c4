// The scene layers follow the playhead on a generated sequence, without GL (placeholder
// view): the bodies, performer points, frustum and trajectory marker show the current LiDAR
// frame; the ground-truth body sits on the true pelvis; toggles and the layer panel stay in
// step; bad ground-truth files are FormatErrors naming the file. The scene mesh `map --mesh`
// writes loads once as its own layer (a broken one is a problem naming the file); the
// frustum takes the calibration it is given; the performer trajectory's panel row and colour
// bar name the value it is coloured by.
#include <vtkCamera.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QSignalSpy>
#include <QTest>

#include "app/window/scene_layers_controller.h"
#include "core/base/error.h"
#include "core/mapping/scene_mesh.h"
#include "core/npz/npz.h"
#include "core/pipeline/scene_layer_data.h"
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
#include "widgets/layers/scene_mesh_layer.h"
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

  void sceneMeshCalibrationAndTrajectoryLabels() {
    auto seq = s4d::Sequence::open(seqDir_);
    QVERIFY(s4d::pipeline::sceneMeshFile(seq->layout()).empty());
    const auto meshPath = seqDir_ / "lidar_data" / (seq->layout().name + "_mesh.ply");
    s4d::TriangleMesh mesh;
    mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}};
    mesh.faces = {{0, 1, 2}, {0, 2, 3}, {0, 1, 4}};
    s4d::mapping::writeMeshPly(meshPath, mesh);
    QCOMPARE(s4d::pipeline::sceneMeshFile(seq->layout()), meshPath);
    QWidget host;
    auto* vp = new s4d::ui::ViewportWidget(s4d::ui::ViewportWidget::Backend::Placeholder, &host);
    auto* panel = new s4d::ui::LayerPanel(&host);
    s4d::ui::PointCloudLayer lidar(vp->renderer(), "LiDAR frame");
    s4d::ui::TrajectoryLayer sensor(vp->renderer(), QColor(250, 200, 60));
    s4d::pipeline::SceneLayerDataOptions options;
    options.loadSceneMap = false;  // the map is the other test's
    s4d::app::SceneLayersController c(vp, panel, &lidar, &sensor, nullptr, options);
    QVERIFY(!panel->checkBox(SceneLayerIds::sceneMesh)->isEnabled());  // until loaded
    c.setSequence(seq);
    c.waitForIdle();
    QVERIFY(c.data() && c.data()->sceneMesh);
    QCOMPARE(c.data()->sceneMeshPath, meshPath);
    QCOMPARE(c.data()->sceneMeshNormals.size(), std::size_t(5));
    QCOMPARE(c.sceneMesh()->faceCount(), std::size_t(3));
    QCOMPARE(c.sceneMesh()->vertexCount(), std::size_t(5));
    QVERIFY(c.sceneMesh()->drawn());
    QVERIFY(panel->checkBox(SceneLayerIds::sceneMesh)->isEnabled());
    for (int frame : {3, 30, 60}) {
      c.setFrame(frame);
      c.waitForIdle();
    }
    QCOMPARE(c.sceneMesh()->uploads(), 1);  // static: stepping frames never re-uploads
    panel->checkBox(SceneLayerIds::sceneMesh)->setChecked(false);
    QVERIFY(!c.sceneMesh()->drawn());
    c.setLayerVisible(SceneLayerIds::sceneMesh, true);
    QVERIFY(c.sceneMesh()->drawn() && panel->checkBox(SceneLayerIds::sceneMesh)->isChecked());
    c.setLayerColour(SceneLayerIds::sceneMesh, QColor(10, 20, 30));
    QCOMPARE(c.sceneMesh()->colour(), QColor(10, 20, 30));

    // The frustum: the label file's camera until a calibration is set, then that one.
    c.setFrame(20);
    QCOMPARE(c.frustum()->frame(), 20);
    QVERIFY(c.frustumCamera());
    s4d::CameraIntrinsics k = *c.frustumCamera();
    k.fx = 1234;
    Eigen::Matrix4d l2c = Eigen::Matrix4d::Identity();
    l2c(2, 3) = 0.25;
    c.setCalibration(k, l2c);
    QCOMPARE(c.frustumCamera()->fx, 1234.0);
    QVERIFY((c.frustumLidarToCamera() - l2c).norm() < 1e-12);
    QCOMPARE(c.frustum()->frame(), 20);
    c.setCalibration(std::nullopt, l2c);  // no camera at all: no frustum
    QCOMPARE(c.frustum()->frame(), -1);
    QVERIFY(!panel->checkBox(SceneLayerIds::frustum)->isEnabled());

    // The performer trajectory's row and colour bar say what colours it.
    QCOMPARE(panel->layerName(SceneLayerIds::performerTrajectory),
             QString("Performer trajectory (speed)"));
    QCOMPARE(QString(c.performerTrajectory()->scalarBar()->GetTitle()),
             QString("performer speed (m/s)"));
    std::vector<double> errors(c.performerTrajectory()->size(), 42.0);
    errors.front() = 10;
    c.setPerformerTrajectoryValues(errors, "G-MPJPE", "mm");
    QCOMPARE(c.performerTrajectoryQuantity(), QString("G-MPJPE"));
    QCOMPARE(panel->layerName(SceneLayerIds::performerTrajectory),
             QString("Performer trajectory (G-MPJPE)"));
    QCOMPARE(QString(c.performerTrajectory()->scalarBar()->GetTitle()),
             QString("performer G-MPJPE (mm)"));
    c.setPerformerTrajectoryValues({}, "G-MPJPE", "mm");  // back to speed
    QCOMPARE(panel->layerName(SceneLayerIds::performerTrajectory),
             QString("Performer trajectory (speed)"));

    // A broken mesh file is a problem naming it; everything else still loads.
    std::filesystem::resize_file(meshPath, 100);
    c.setSequence(s4d::Sequence::open(seqDir_));
    c.waitForIdle();
    QVERIFY(c.data());
    QVERIFY(!c.data()->sceneMesh);
    bool named = false;
    for (const auto& p : c.data()->problems)
      named = named || p.find(meshPath.filename().string()) != std::string::npos;
    QVERIFY(named);
    QVERIFY(!c.data()->imu.empty());
    QCOMPARE(c.sceneMesh()->faceCount(), std::size_t(0));
    QVERIFY(!panel->checkBox(SceneLayerIds::sceneMesh)->isEnabled());
    std::filesystem::remove(meshPath);
  }
};

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  SceneLayersPlayheadTest test;
  return QTest::qExec(&test, argc, argv);
}
#include "test_scene_layers_playhead.moc"
