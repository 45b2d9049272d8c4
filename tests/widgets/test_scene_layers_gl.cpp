// The 3D view's layers on known scenes through the OpenGL backend (xcb, under xvfb-run):
// each layer changes the pixels where it should and toggling it off restores the background;
// the body mesh renders at its pose; the scene mesh draws shaded (a tilted face darker than
// one facing the camera), toggles, recolours and is uploaded once; picking returns the point under
// the cursor, snaps to it from a few pixels away and ignores points behind the surface; a real
// mouse click selects.
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCommand.h>
#include <vtkNew.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <QApplication>
#include <QMouseEvent>
#include <QSignalSpy>
#include <QTest>

#include "core/base/error.h"
#include "core/body/lbs.h"
#include "core/body/procedural_body.h"
#include "core/model/point_cloud.h"
#include "core/pointcloud/scene_lod.h"
#include "gl_test_view.h"
#include "scene_layers_measure.h"
#include "tests/support/test_support.h"
#include "vtk_error_guard.h"
#include "widgets/layers/body_mesh_layer.h"
#include "widgets/layers/camera_frustum_layer.h"
#include "widgets/layers/human_points_layer.h"
#include "widgets/layers/point_cloud_layer.h"
#include "widgets/layers/scene_map_layer.h"
#include "widgets/layers/scene_mesh_layer.h"
#include "widgets/layers/trajectory_layer.h"
#include "widgets/viewport/interaction_detail.h"
#include "widgets/viewport/point_picker.h"
#include "widgets/viewport/viewport_picker.h"
#include "widgets/viewport/viewport_widget.h"
#include "widgets/viewport/vtk_gl_widget.h"

using s4d::ui::ViewportWidget;
using s4d::ui::testing::View;

namespace {

// The clear colour is exactly (0, 0, 255); the blue end of a colour map is not.
bool isBackground(QColor c) {
  return c.red() < 6 && c.green() < 6 && c.blue() > 249;
}

// A 2 m x 2 m grid of points on z = 0, `step` apart.
s4d::PointCloud grid(float step, float z = 0.0f) {
  s4d::PointCloud c;
  const int n = static_cast<int>(std::lround(1.0f / step));
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j) c.xyz.emplace_back(i * step, j * step, z);
  return c;
}

// Counts pixels that are not the background inside a rectangle of the image.
int nonBackground(const QImage& img, QRect r) {
  int n = 0;
  r = r.intersected(img.rect());
  for (int y = r.top(); y <= r.bottom(); ++y)
    for (int x = r.left(); x <= r.right(); ++x) n += isBackground(img.pixelColor(x, y)) ? 0 : 1;
  return n;
}

// The image pixel (Qt, top-left origin, physical pixels) of a world point.
QPoint imagePixel(ViewportWidget* vp, const Eigen::Vector3d& w) {
  const Eigen::Vector3d d = s4d::ui::worldToDisplay(vp->renderer(), w);
  const int h = vp->renderer()->GetSize()[1];
  return QPoint(static_cast<int>(std::lround(d.x())), h - 1 - static_cast<int>(std::lround(d.y())));
}

}  // namespace

class SceneLayersGlTest : public QObject {
  Q_OBJECT
 private:
  CountingOutputWindow* vtkErrors_ = nullptr;

 private slots:
  void initTestCase() {
    vtkErrors_ = installVtkErrorGuard();
    QCOMPARE(QGuiApplication::platformName(), QString("xcb"));
  }

  void lodLevelFollowsTheBudget() {
    QCOMPARE(s4d::ui::chooseLodLevel({1000, 400, 100}, 500), 1);
    QCOMPARE(s4d::ui::chooseLodLevel({1000, 400, 100}, 5000), 0);
    QCOMPARE(s4d::ui::chooseLodLevel({1000, 400, 100}, 50), 2);  // nothing fits: coarsest
    QCOMPARE(s4d::ui::chooseLodLevel({}, 50), -1);
  }

  // While moving, the point layers share a budget (in proportion to their points) and the
  // budget follows the timed draws; a draw limit thins what is drawn, in pixels too.
  void interactionLevelBoundsThePointsDrawn() {
    using s4d::ui::adaptedBudget;
    using s4d::ui::interactionLimits;
    QCOMPARE(interactionLimits({100, 50}, 1000), (std::vector<std::size_t>{0, 0}));  // all fit
    QCOMPARE(interactionLimits({300000, 100000}, 100000), (std::vector<std::size_t>{75000, 25000}));
    QCOMPARE(interactionLimits({0, 200}, 100), (std::vector<std::size_t>{0, 100}));
    s4d::ui::InteractionDetailOptions o;  // 20k..150k points, 30 ms a draw
    QCOMPARE(adaptedBudget(o, 100000, 100000, 60.0), std::size_t{75000});  // halfway to 50k
    QCOMPARE(adaptedBudget(o, 100000, 100000, 1.0), std::size_t{150000});  // capped
    QCOMPARE(adaptedBudget(o, 30000, 30000, 300.0), std::size_t{20000});   // floored
    QCOMPARE(adaptedBudget(o, 40000, 0, 50.0), std::size_t{40000});        // nothing timed
    QCOMPARE(s4d::ui::startingBudget(o), std::size_t{20000});  // untimed: from the floor
    o.targetDrawMs = 0;
    QCOMPARE(adaptedBudget(o, 40000, 40000, 500.0), std::size_t{150000});  // fixed budget
    QCOMPARE(s4d::ui::startingBudget(o), std::size_t{150000});

    View v;
    QVERIFY(QTest::qWaitForWindowExposed(&v.window));
    s4d::ui::PointCloudLayer layer(v.vp->renderer(), "grid");
    layer.setPointSize(3);
    layer.setCloud(grid(0.01f), 7);  // 40401 points
    v.lookDown();
    const QImage full = v.render();
    const QRect centre(full.width() / 2 - 40, full.height() / 2 - 40, 80, 80);
    const int fullPixels = nonBackground(full, centre);
    QVERIFY(fullPixels > 5000);
    layer.setDrawLimit(4000);
    QCOMPARE(layer.drawnCount(), std::size_t{3673});  // every 11th of 40401
    QCOMPARE(layer.pointCount(), std::size_t{40401});
    const int thinPixels = nonBackground(v.render(), centre);
    QVERIFY2(thinPixels > 0 && thinPixels < fullPixels * 2 / 3,
             qPrintable(QString("%1 of %2 pixels").arg(thinPixels).arg(fullPixels)));
    layer.setCloud(grid(0.02f), 8);  // the limit holds for the next cloud: 10201 points
    QCOMPARE(layer.drawnCount(), std::size_t{3401});  // every 3rd
    layer.setDrawLimit(0);
    QCOMPARE(layer.drawnCount(), std::size_t{10201});

    // A view's first moving draw (a scrub's first composite) is thinned to the floor, not
    // the ceiling: no draw was timed yet. The timed draw then sets the budget.
    s4d::ui::InteractionDetailOptions f;
    f.pointBudget = 10000;
    f.minPointBudget = 2000;
    s4d::ui::InteractionDetail detail(v.vp, f);
    detail.addLayer(&layer);
    QCOMPARE(layer.drawnCount(), std::size_t{10201});  // at rest: all of them
    detail.moved();
    QCOMPARE(detail.budget(), std::size_t{2000});
    QCOMPARE(layer.drawnCount(), std::size_t{1701});  // every 6th of 10201
    v.vp->requestRender();
    QTRY_VERIFY_WITH_TIMEOUT(detail.lastDrawMs() >= 0, 10000);
    QCOMPARE(detail.budget(), adaptedBudget(f, 2000, 1701, detail.lastDrawMs()));
    QCOMPARE(vtkErrors_->errors, 0);
  }

  // A step whose pieces are not all in (renders held, or another pane's frame on its way)
  // or whose moving draw is not shown yet is still a move: the rest timer waits for it, so a
  // slow step is drawn at the interaction level and the full detail only comes once that
  // draw is shown and the whole frame is in.
  void restWaitsForTheFrameInProgress() {
    View v;
    QVERIFY(QTest::qWaitForWindowExposed(&v.window));
    s4d::ui::PointCloudLayer layer(v.vp->renderer(), "grid");
    layer.setCloud(grid(0.01f), 1);  // 40401 points
    v.lookDown();
    v.render();
    s4d::ui::InteractionDetailOptions o;
    o.pointBudget = o.minPointBudget = 4000;
    o.targetDrawMs = 0;  // a fixed budget
    o.restMs = 40;
    s4d::ui::InteractionDetail detail(v.vp, o);
    detail.addLayer(&layer);
    double drawnBeforeRest = -2;
    connect(&detail, &s4d::ui::InteractionDetail::rested, this,
            [&] { drawnBeforeRest = detail.lastDrawMs(); });
    v.vp->holdRenders(10000);  // the step's pieces are late
    detail.moved();
    v.vp->requestRender();
    QTest::qWait(8 * o.restMs);
    QVERIFY(detail.moving());  // the old timer rested here: the full detail drawn next
    QCOMPARE(layer.drawnCount(), std::size_t{3673});  // every 11th of 40401
    QCOMPARE(drawnBeforeRest, -2.0);
    bool videoLate = true;  // another pane's piece (the video frame) is still on its way
    detail.setFrameInProgress([&] { return videoLate; });
    v.vp->releaseRenders();  // the view's pieces are in: drawn thinned
    QTRY_VERIFY_WITH_TIMEOUT(detail.lastDrawMs() >= 0 && !v.vp->renderPending(), 10000);
    QTest::qWait(8 * o.restMs);
    QVERIFY(detail.moving());  // still waiting for the video frame
    videoLate = false;         // the whole frame is in: the rest follows
    QTRY_VERIFY_WITH_TIMEOUT(!detail.moving(), 10000);
    QVERIFY2(drawnBeforeRest >= 0, "rested before the held frame's moving draw was shown");
    QCOMPARE(layer.drawnCount(), layer.pointCount());
    QCOMPARE(vtkErrors_->errors, 0);
  }

  // At rest the point layers draw every point only up to the rest budget, so the one draw
  // that blocks the GUI thread after a move is bounded too: each draw's points are counted
  // as it starts. The rest budget follows the timed rest draws within its bounds.
  void restLevelIsBoundedByTheRestBudget() {
    using s4d::ui::adaptedBudget;
    using s4d::ui::restBudgetOptions;
    s4d::ui::InteractionDetailOptions d;  // rest: 150k..300k points, 90 ms a draw
    QCOMPARE(adaptedBudget(restBudgetOptions(d), 300000, 300000, 180.0), std::size_t{225000});
    QCOMPARE(adaptedBudget(restBudgetOptions(d), 150000, 150000, 900.0), std::size_t{150000});
    QCOMPARE(adaptedBudget(restBudgetOptions(d), 300000, 300000, 10.0), std::size_t{300000});
    QCOMPARE(s4d::ui::startingRestBudget(d), std::size_t{150000});  // untimed: from the floor
    {
      s4d::ui::InteractionDetailOptions fixed = d;
      fixed.targetRestDrawMs = 0;
      QCOMPARE(s4d::ui::startingRestBudget(fixed), std::size_t{300000});
      fixed = d;
      fixed.restPointBudget = 0;  // every point at rest
      QCOMPARE(s4d::ui::startingRestBudget(fixed), std::size_t{0});
      fixed = d;
      fixed.restPointBudget = 100000;  // a floor above the ceiling: the ceiling
      QCOMPARE(s4d::ui::startingRestBudget(fixed), std::size_t{100000});
    }

    View v;
    QVERIFY(QTest::qWaitForWindowExposed(&v.window));
    s4d::ui::PointCloudLayer layer(v.vp->renderer(), "grid");
    layer.setCloud(grid(0.01f), 1);  // 40401 points
    v.lookDown();
    v.render();
    s4d::ui::InteractionDetailOptions o;
    o.pointBudget = o.minPointBudget = 4000;
    o.targetDrawMs = 0;  // fixed budgets
    o.restPointBudget = 10000;
    o.targetRestDrawMs = 0;
    o.restMs = 40;
    // The points each draw starts with.
    struct Draws {
      std::vector<std::size_t> points;
      s4d::ui::PointCloudLayer* layer;
    } draws{{}, &layer};
    vtkNew<vtkCallbackCommand> count;
    count->SetClientData(&draws);
    count->SetCallback([](vtkObject*, unsigned long, void* d, void*) {
      auto* x = static_cast<Draws*>(d);
      x->points.push_back(x->layer->drawnCount());
    });
    const unsigned long counter = v.vp->renderWindow()->AddObserver(vtkCommand::StartEvent, count);
    s4d::ui::InteractionDetail detail(v.vp, o);
    detail.addLayer(&layer);  // at rest already: thinned to the rest budget at once
    QCOMPARE(layer.drawnCount(), std::size_t{8081});  // every 5th of 40401
    for (int move = 0; move < 3; ++move) {
      detail.moved();
      QCOMPARE(layer.drawnCount(), std::size_t{3673});  // moving: every 11th
      v.vp->requestRender();
      QTRY_VERIFY_WITH_TIMEOUT(!detail.moving(), 10000);
      QTRY_VERIFY_WITH_TIMEOUT(!v.vp->renderPending(), 10000);
    }
    v.vp->renderWindow()->RemoveObserver(counter);
    QVERIFY(draws.points.size() >= 6);                 // a moving and a rest draw per move
    QCOMPARE(draws.points.back(), std::size_t{8081});  // the last draw was at rest
    for (std::size_t n : draws.points)
      QVERIFY2(n <= o.restPointBudget, qPrintable(QString("a draw of %1 points").arg(n)));
    QVERIFY(detail.lastRestDrawMs() >= 0);  // the rest draw was timed

    o.restPointBudget = 0;  // no rest budget: every point at rest
    detail.setOptions(o);
    QCOMPARE(layer.drawnCount(), layer.pointCount());

    // The adaptive rest budget (the studio's): before any rest draw was timed a fresh view
    // draws its floor, not the 300k ceiling.
    s4d::ui::PointCloudLayer dense(v.vp->renderer(), "dense");
    dense.setCloud(grid(0.004f), 1);  // 251001 points
    s4d::ui::InteractionDetail adaptive(v.vp, d);
    adaptive.addLayer(&dense);
    QVERIFY2(dense.drawnCount() <= 150000 && dense.drawnCount() >= 75000,
             qPrintable(QString("%1 points at rest").arg(dense.drawnCount())));
    QCOMPARE(vtkErrors_->errors, 0);
  }

  void sceneMapDrawsTheLevelInBudgetAndToggles() {
    View v;
    QVERIFY(QTest::qWaitForWindowExposed(&v.window));
    auto lod = std::make_shared<s4d::SceneLod>();
    for (float step : {0.01f, 0.02f, 0.05f}) {
      s4d::SceneLodLevel level;
      level.voxelSize = step;
      level.cloud = grid(step);
      lod->levels.push_back(std::move(level));
    }
    s4d::ui::SceneMapLayerOptions options;
    options.pointBudget = 12000;  // 0.01: 40401, 0.02: 10201, 0.05: 1681 points
    options.pointSize = 3;
    s4d::ui::SceneMapLayer layer(v.vp->renderer(), options);
    layer.setLod(lod);
    QCOMPARE(layer.level(), 1);
    QCOMPARE(layer.pointCount(), lod->levels[1].cloud.size());
    v.lookDown();
    QImage img = v.render();
    const QRect centre(img.width() / 2 - 20, img.height() / 2 - 20, 40, 40);
    QVERIFY(nonBackground(img, centre) > 1200);  // the grid covers the centre
    QVERIFY(nonBackground(img, QRect(0, 0, 10, 10)) == 0);
    layer.setVisible(false);
    img = v.render();
    QCOMPARE(nonBackground(img, centre), 0);
    layer.setVisible(true);
    layer.setPointBudget(2000);
    QCOMPARE(layer.level(), 2);
    QCOMPARE(vtkErrors_->errors, 0);
  }

  void bodyMeshRendersAtItsPoseAndToggles() {
    View v;
    QVERIFY(QTest::qWaitForWindowExposed(&v.window));
    s4d::ProceduralBodyOptions bodyOptions;
    bodyOptions.gridSpacing = 0.05;
    const s4d::BodyModel model = s4d::makeProceduralBodyModel(bodyOptions);
    const s4d::ShapedBody shaped = s4d::shapeBody(model, {});
    s4d::SmplPose pose{};
    pose[0] = M_PI / 2;  // template Y-up -> world Z-up: stand the body upright
    const Eigen::Vector3d trans(1.0, 0.0, 0.0);
    const auto frame = s4d::evaluateFrame(model, shaped, pose, trans);
    s4d::ui::BodyMeshLayer layer(v.vp->renderer(), "IMU", QColor(255, 0, 0));
    layer.setTopology(model.faces(), model.vertexCount());
    QVERIFY(!layer.drawn());  // no frame yet
    layer.setVertices(frame.vertices, 12);
    QCOMPARE(layer.frame(), 12);
    QVERIFY(layer.drawn());
    // Side view from -Y: the body stands at x = 1 (pelvis at joints[0]).
    vtkCamera* cam = v.vp->renderer()->GetActiveCamera();
    cam->SetFocalPoint(0, 0, 0);
    cam->SetPosition(0, -6, 0);
    cam->SetViewUp(0, 0, 1);
    v.vp->renderer()->ResetCameraClippingRange();
    QImage img = v.render();
    const Eigen::Vector3d pelvis = frame.joints.row(0).transpose();
    const QPoint atBody = imagePixel(v.vp, pelvis);
    const QPoint mirrored = imagePixel(v.vp, Eigen::Vector3d(-pelvis.x(), pelvis.y(), pelvis.z()));
    const QColor c = img.pixelColor(atBody);
    QVERIFY2(c.red() > 60 && c.green() < 40 && c.blue() < 40, qPrintable(c.name()));  // shaded red
    QVERIFY(isBackground(img.pixelColor(mirrored)));
    const QPoint head = imagePixel(v.vp, frame.joints.row(15).transpose());
    QVERIFY(head.y() < atBody.y() - 20);  // upright: the head is above the pelvis on screen
    QVERIFY(!isBackground(img.pixelColor(head)));
    layer.setVisible(false);
    img = v.render();
    QVERIFY(isBackground(img.pixelColor(atBody)));
    layer.setVisible(true);
    layer.clearFrame();
    QVERIFY(!layer.drawn());
    QCOMPARE(vtkErrors_->errors, 0);
  }

  void sceneMeshDrawsShadedTogglesAndUploadsOnce() {
    View v;
    QVERIFY(QTest::qWaitForWindowExposed(&v.window));
    v.lookDown(4.0);
    auto mesh = std::make_shared<s4d::TriangleMesh>();
    // A flat quad on z = 0 facing the camera, and one tilted 60 degrees beside it.
    mesh->vertices = {{-1.0f, -0.5f, 0.0f}, {0.2f, -0.5f, 0.0f}, {0.2f, 0.5f, 0.0f},
                      {-1.0f, 0.5f, 0.0f},  {0.4f, -0.5f, 0.0f}, {0.9f, -0.5f, 0.866f},
                      {0.9f, 0.5f, 0.866f}, {0.4f, 0.5f, 0.0f}};
    mesh->faces = {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}};
    const auto normals = s4d::ui::meshVertexNormals(*mesh);
    QCOMPARE(normals.size(), std::size_t(8));
    for (int i = 0; i < 4; ++i) QVERIFY((normals[i] - Eigen::Vector3f(0, 0, 1)).norm() < 1e-6f);
    QVERIFY((normals[5] - Eigen::Vector3f(-0.866f, 0, 0.5f)).norm() < 1e-3f);

    s4d::ui::SceneMeshLayer layer(v.vp->renderer(), QColor(200, 100, 50));
    QVERIFY(!layer.drawn());  // nothing to draw yet
    layer.setMesh(mesh);
    QCOMPARE(layer.faceCount(), std::size_t(4));
    QCOMPARE(layer.uploads(), 1);
    QVERIFY(layer.drawn());
    QImage img = v.render();
    const QPoint flatAt = imagePixel(v.vp, {-0.4, 0.0, 0.0});
    const QPoint tiltedAt = imagePixel(v.vp, {0.65, 0.0, 0.433});
    const QColor flat = img.pixelColor(flatAt), tilted = img.pixelColor(tiltedAt);
    QVERIFY2(flat.red() > 150 && flat.red() > flat.green() && flat.green() > flat.blue(),
             qPrintable(flat.name()));
    QVERIFY2(!isBackground(tilted) && tilted.red() > tilted.blue(), qPrintable(tilted.name()));
    QVERIFY2(flat.red() > tilted.red() + 25,
             qPrintable(flat.name() + " vs " + tilted.name()));  // shaded, not flat colour
    QVERIFY(isBackground(img.pixelColor(imagePixel(v.vp, {-0.4, 0.8, 0.0}))));
    layer.setVisible(false);
    img = v.render();
    QVERIFY(isBackground(img.pixelColor(flatAt)));
    QVERIFY(isBackground(img.pixelColor(tiltedAt)));
    layer.setVisible(true);
    layer.setColour(QColor(40, 220, 60));
    img = v.render();
    const QColor green = img.pixelColor(flatAt);
    QVERIFY2(green.green() > 150 && green.red() < 100, qPrintable(green.name()));
    QCOMPARE(layer.uploads(), 1);  // toggling, recolouring and drawing never re-upload
    // Bad meshes are refused before anything changes.
    auto bad = std::make_shared<s4d::TriangleMesh>(*mesh);
    bad->faces.push_back({0, 1, 99});
    QVERIFY_THROWS_EXCEPTION(s4d::InvalidArgument, layer.setMesh(bad));
    QVERIFY_THROWS_EXCEPTION(s4d::InvalidArgument,
                             layer.setMesh(mesh, std::vector<Eigen::Vector3f>(3)));
    QCOMPARE(layer.faceCount(), std::size_t(4));
    layer.clear();
    QVERIFY(!layer.drawn());
    img = v.render();
    QVERIFY(isBackground(img.pixelColor(flatAt)));
    QCOMPARE(vtkErrors_->errors, 0);
  }

  void humanPointsFrustumAndTrajectoryToggleVisibly() {
    View v;
    QVERIFY(QTest::qWaitForWindowExposed(&v.window));
    v.lookDown(5.0);
    const QImage empty = v.render();
    QCOMPARE(nonBackground(empty, empty.rect()), 0);

    s4d::ui::HumanPointsLayer human(v.vp->renderer(), QColor(255, 0, 255));
    std::vector<Eigen::Vector3f> pts;
    for (int i = 0; i < 50; ++i) pts.emplace_back(-1.0f + 0.01f * i, 0.5f, 0.0f);
    human.setPoints(pts, 3);
    QCOMPARE(human.frame(), 3);
    QImage img = v.render();
    const QPoint h = imagePixel(v.vp, {-0.75, 0.5, 0.0});
    QVERIFY(nonBackground(img, QRect(h - QPoint(4, 4), QSize(9, 9))) > 10);
    human.setVisible(false);
    img = v.render();
    QCOMPARE(nonBackground(img, QRect(h - QPoint(4, 4), QSize(9, 9))), 0);

    // A camera at (1, -0.5, 0) looking down -Z (OpenCV z forward = world -Z).
    s4d::CameraIntrinsics k;
    k.width = 100;
    k.height = 80;
    k.fx = k.fy = 100;
    k.cx = 50;
    k.cy = 40;
    Eigen::Matrix4d camToWorld = Eigen::Matrix4d::Identity();
    camToWorld.block<3, 3>(0, 0) << 1, 0, 0, 0, -1, 0, 0, 0, -1;
    camToWorld.block<3, 1>(0, 3) << 1.0, -0.5, 0.0;
    const Eigen::Matrix4d worldToCam = camToWorld.inverse();
    const auto fp = s4d::ui::frustumPoints(k, worldToCam, 1.0);
    QVERIFY((fp[0] - Eigen::Vector3d(1.0, -0.5, 0.0)).norm() < 1e-12);
    // Pixel (0, 0) at depth 1: camera (-0.5, -0.4, 1) -> world (0.5, -0.1, -1).
    QVERIFY((fp[1] - Eigen::Vector3d(0.5, -0.1, -1.0)).norm() < 1e-12);
    s4d::ui::CameraFrustumLayer frustum(v.vp->renderer(), QColor(0, 255, 0));
    frustum.setCamera(k, worldToCam, 4);
    img = v.render();
    const QPoint apex = imagePixel(v.vp, fp[0]);
    QVERIFY(nonBackground(img, QRect(apex - QPoint(3, 3), QSize(7, 7))) > 3);
    frustum.setVisible(false);
    img = v.render();
    QCOMPARE(nonBackground(img, QRect(apex - QPoint(3, 3), QSize(7, 7))), 0);

    s4d::Trajectory traj;
    for (int i = 0; i < 20; ++i) {
      s4d::TimedPose p;
      p.time = 0.1 * i;
      p.translation = Eigen::Vector3d(-1.0 + 0.1 * i, -1.0, 0.0);  // 1 m/s
      traj.push_back(p);
    }
    const auto speeds = s4d::ui::trajectorySpeeds(traj);
    QCOMPARE(speeds.size(), traj.size());
    for (double s : speeds) QVERIFY(std::abs(s - 1.0) < 1e-9);
    s4d::ui::TrajectoryLayer line(v.vp->renderer(), QColor(255, 255, 0));
    line.setTrajectory(traj);
    std::vector<double> ramp(traj.size());
    for (std::size_t i = 0; i < ramp.size(); ++i) ramp[i] = static_cast<double>(i);
    line.setScalars(ramp, "index");
    QVERIFY(line.hasScalars());
    img = v.render();
    // Start blue, end red: coloured by the value, not the layer colour.
    const QColor first = img.pixelColor(imagePixel(v.vp, {-0.95, -1.0, 0.0}));
    const QColor last = img.pixelColor(imagePixel(v.vp, {0.85, -1.0, 0.0}));
    QVERIFY2(last.red() > 150 && last.blue() < 80, qPrintable(last.name()));
    QVERIFY2(first.blue() > 150 && first.red() < 80 && !isBackground(first),
             qPrintable(first.name()));
    line.setVisible(false);
    img = v.render();
    QVERIFY(isBackground(img.pixelColor(imagePixel(v.vp, {0.85, -1.0, 0.0}))));
    QCOMPARE(vtkErrors_->errors, 0);
  }

  void pickingReturnsThePointUnderTheCursorAndSnaps() {
    View v;
    QVERIFY(QTest::qWaitForWindowExposed(&v.window));
    auto lod = std::make_shared<s4d::SceneLod>();
    s4d::SceneLodLevel level;
    level.cloud = grid(0.1f);                    // front surface at z = 0 ...
    for (const auto& p : grid(0.1f, -1.0f).xyz)  // ... and a hidden copy 1 m below, offset
      level.cloud.xyz.emplace_back(p.x() + 0.03f, p.y() + 0.03f, p.z());
    lod->levels.push_back(std::move(level));
    s4d::ui::SceneMapLayer scene(v.vp->renderer());
    scene.setLod(lod);
    v.lookDown(4.0);
    v.render();
    const Eigen::Vector3d target(0.3, -0.2, 0.0);
    const Eigen::Vector3d d = s4d::ui::worldToDisplay(v.vp->renderer(), target);
    std::vector<vtkActor*> actors{scene.actor()};
    s4d::ui::PointPick pick = s4d::ui::pickNearestPoint(v.vp->renderer(), actors, d.x(), d.y());
    QVERIFY(pick.hit);
    QVERIFY2((pick.point - target).norm() < 1e-6,
             qPrintable(QString::number((pick.point - target).norm())));
    QVERIFY(pick.pixelDistance < 0.5);
    // Snapping: 4 px off still selects the same point; behind-surface points never win even
    // where they project closer to the cursor.
    pick = s4d::ui::pickNearestPoint(v.vp->renderer(), actors, d.x() + 3, d.y() + 2.5);
    QVERIFY(pick.hit);
    QVERIFY((pick.point - target).norm() < 1e-6);
    QVERIFY(std::abs(pick.point.z()) < 1e-6);
    // Far from every point (outside the grid) nothing is picked.
    const Eigen::Vector3d outside = s4d::ui::worldToDisplay(v.vp->renderer(), {1.6, 0.0, 0.0});
    QVERIFY(!s4d::ui::pickNearestPoint(v.vp->renderer(), actors, outside.x(), outside.y()).hit);

    // A real click on the surface selects the point and emits it; a drag does not.
    s4d::ui::ViewportPicker picker(v.vp);
    picker.addTarget(scene.actor(), "scene map");
    QSignalSpy picked(&picker, &s4d::ui::ViewportPicker::pointPicked);
    const double dpr = v.vp->devicePixelRatioF();
    const int h = v.vp->renderer()->GetSize()[1];
    const QPointF logical(d.x() / dpr, (h - d.y()) / dpr);
    QWidget* surface = v.vp->surfaceWidget();
    auto send = [&](QEvent::Type type, QPointF pos, Qt::MouseButton b, Qt::MouseButtons bs) {
      QMouseEvent e(type, pos, surface->mapToGlobal(pos), b, bs, Qt::NoModifier);
      QApplication::sendEvent(surface, &e);
    };
    send(QEvent::MouseButtonPress, logical, Qt::LeftButton, Qt::LeftButton);
    send(QEvent::MouseButtonRelease, logical, Qt::LeftButton, Qt::NoButton);
    QCOMPARE(picked.count(), 1);
    const QVector3D got = picked.at(0).at(0).value<QVector3D>();
    QVERIFY((Eigen::Vector3d(got.x(), got.y(), got.z()) - target).norm() < 1e-5);
    QCOMPARE(picked.at(0).at(1).toString(), QString("scene map"));
    QVERIFY(picker.selection().hit);
    send(QEvent::MouseButtonPress, logical, Qt::LeftButton, Qt::LeftButton);
    for (int i = 1; i <= 5; ++i)
      send(QEvent::MouseMove, logical + QPointF(6.0 * i, 0), Qt::NoButton, Qt::LeftButton);
    send(QEvent::MouseButtonRelease, logical + QPointF(30, 0), Qt::LeftButton, Qt::NoButton);
    QCOMPARE(picked.count(), 1);
    // Hover: moving with no button reports the point under the cursor.
    QSignalSpy hovered(&picker, &s4d::ui::ViewportPicker::pointHovered);
    send(QEvent::MouseMove, logical, Qt::NoButton, Qt::NoButton);
    QVERIFY(hovered.wait(1000));
    QCOMPARE(vtkErrors_->errors, 0);
  }

  // Measurements, not requirements: run with S4D_MEASURE=1 (scene_layers_measure.h).
  void measureFrameStepAndSceneOpen() {
    if (qEnvironmentVariable("S4D_MEASURE") != "1") QSKIP("set S4D_MEASURE=1 to measure");
    s4d::ui::testing::measureFrameStepAndSceneOpen();
  }
};

int main(int argc, char** argv) {
  s4d::ui::VtkGlWidget::prepareApplication();
  QApplication app(argc, argv);
  SceneLayersGlTest test;
  return QTest::qExec(&test, argc, argv);
}
#include "test_scene_layers_gl.moc"
