// The calibration controller offscreen on a light generated sequence: 12 picks simulated
// from the true calibration (ground_truth/calibration.json) at 1 px noise by emitting the
// video pane's and the 3D picker's signals, in both orders; the solve is within 0.3 deg and
// 3 cm of the truth and equals the headless `pnp` for the same pairs within 1e-9; the
// overlays take the stored lidar2cam; undo removes a pair and restores the previous
// extrinsics; a re-picked outlier is flagged; too few and collinear pairs are refused with a
// message and nothing stored; the ground plane and R_WI are stored (undoable).
#include <QAction>
#include <QMenu>
#include <QSignalSpy>
#include <QTest>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <map>
#include <random>
#include <set>

#include <nlohmann/json.hpp>

#include "app/project/project_session.h"
#include "app/window/action_registry.h"
#include "app/window/calibration_controller.h"
#include "app/window/main_window.h"
#include "app/window/review_panes_controller.h"
#include "app/window/scene_layers_controller.h"
#include "app/window/sequence_view_controller.h"
#include "core/pointcloud/scene_lod.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"
#include "core/project/undo_stack.h"
#include "core/sequence/sequence.h"
#include "core/synth/generator.h"
#include "core/synth/synth_options.h"
#include "test_support.h"
#include "tests/core/commands/command_runner.h"
#include "widgets/panels/calibration_panel.h"
#include "widgets/timeline/playback_controller.h"
#include "widgets/video/video_pane.h"

using namespace s4d;

namespace {

struct Truth {
  CameraIntrinsics camera;
  Eigen::Isometry3d lidarToCamera = Eigen::Isometry3d::Identity();
};

Truth readTruth(const std::filesystem::path& seq) {
  std::ifstream in(seq / "ground_truth" / "calibration.json");
  const auto j = nlohmann::json::parse(in);
  const auto& rgb = j["RGB_info"];
  Truth t;
  t.camera.width = rgb["width"].get<int>();
  t.camera.height = rgb["height"].get<int>();
  t.camera.fx = rgb["intrinsics"][0].get<double>();
  t.camera.fy = rgb["intrinsics"][1].get<double>();
  t.camera.cx = rgb["intrinsics"][2].get<double>();
  t.camera.cy = rgb["intrinsics"][3].get<double>();
  for (int i = 0; i < 5; ++i) t.camera.dist[i] = rgb["dist"][i].get<double>();
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = rgb["lidar2cam"][r][c].get<double>();
  t.lidarToCamera = Eigen::Isometry3d(m);
  return t;
}

struct Pick {
  double u, v;
  QVector3D point;
};

}  // namespace

class CalibrationControllerTest : public QObject {
  Q_OBJECT
  std::unique_ptr<test::TempDir> dir_;
  std::filesystem::path seqDir_;
  QString seq_;
  Truth truth_;
  std::unique_ptr<app::MainWindow> w_;
  app::CalibrationController* calib_ = nullptr;
  static constexpr int kFrame = 40;

  void open(const char* projectName) {
    w_ = std::make_unique<app::MainWindow>();
    w_->setProjectFileOverride(QString::fromStdString((dir_->path() / projectName).string()));
    calib_ = w_->findChild<app::CalibrationController*>();
    if (!calib_) calib_ = new app::CalibrationController(w_.get());
    w_->show();
    QSignalSpy extras(w_->reviewPanes(), &app::ReviewPanesController::extrasLoaded);
    w_->openSequence(seq_);
    QVERIFY(extras.wait(60000));
    QVERIFY(w_->project());
    QVERIFY(calib_->session());
    w_->playback()->setCurrentFrame(kFrame);
  }

  // n LiDAR points of frame kFrame seen by the true camera, their pixels with 1 px noise.
  std::vector<Pick> simulatePicks(int n, unsigned seed) {
    const Sequence* seq = w_->sequenceView()->sequence();
    // The scene map (the picker snaps to it too) covers the whole image; the LiDAR frame's
    // scan lines cross only part of it.
    auto* layers = w_->sequenceView()->sceneLayers();
    [&] { QTRY_VERIFY_WITH_TIMEOUT(layers->data(), 60000); }();
    std::shared_ptr<const PointCloud> cloud = seq->lidarFrame(kFrame);
    if (layers->data() && layers->data()->sceneLod && !layers->data()->sceneLod->levels.empty())
      cloud = std::shared_ptr<const PointCloud>(layers->data()->sceneLod,
                                                &layers->data()->sceneLod->levels.back().cloud);
    const Eigen::Isometry3d worldToCam =
        truth_.lidarToCamera * seq->lidarTrajectory()[kFrame].isometry().inverse();
    std::vector<Pick> candidates;
    for (const Eigen::Vector3f& p : cloud->xyz) {
      const QVector3D q(p.x(), p.y(), p.z());  // the picker's float precision
      const Eigen::Vector3d pw(q.x(), q.y(), q.z());
      const auto px = projectWorldPoint(truth_.camera, worldToCam, pw);
      // Within 12 m, as an annotator picks what is clearly visible.
      if (px && (worldToCam * pw).z() < 12.0 && px->x() > 20 && px->y() > 20 &&
          px->x() < truth_.camera.width - 20 && px->y() < truth_.camera.height - 20)
        candidates.push_back({px->x(), px->y(), q});
    }
    std::printf("%zu points of %zu seen by the true camera\n", candidates.size(), cloud->size());
    std::mt19937 rng(seed);
    std::shuffle(candidates.begin(), candidates.end(), rng);
    // Spread over the image as an annotator would: one pick in each cell of a 4 x 3 grid
    // (shuffled candidates: a random point of the cell), then anywhere for empty cells.
    std::vector<Pick> out;
    std::normal_distribution<double> noise(0, 1.0);
    std::map<int, int> perCell;
    const double cw = truth_.camera.width / 4.0, ch = truth_.camera.height / 3.0;
    for (int limit = 1; limit <= n && static_cast<int>(out.size()) < n; ++limit) {
      for (std::size_t k = 0; k < candidates.size(); ++k) {
        const Pick& c = candidates[k];
        if (static_cast<int>(out.size()) == n) break;
        int& count = perCell[int(c.u / cw) + 4 * int(c.v / ch)];
        if (count >= limit || std::isnan(c.u)) continue;
        ++count;
        out.push_back({c.u + noise(rng), c.v + noise(rng), c.point});
        candidates[k].u = std::nan("");  // used
      }
    }
    return out;
  }

  void pickPair(const Pick& p, bool pixelFirst) {
    auto* picker = w_->sequenceView()->sceneLayers();
    if (pixelFirst) {
      emit w_->videoPane()->pixelPicked(p.u, p.v);
      QVERIFY(calib_->hasPendingPixel());
      emit picker->pointPicked(p.point, "LiDAR frame");
    } else {
      emit picker->pointPicked(p.point, "scene map");
      QVERIFY(calib_->hasPendingPoint());
      emit w_->videoPane()->pixelPicked(p.u, p.v);
    }
    QVERIFY(!calib_->hasPendingPixel() && !calib_->hasPendingPoint());
  }

  std::optional<calib::StoredExtrinsics> stored() {
    const auto v = w_->project()->store().get(annotation_kinds::kExtrinsics, "lidar2cam");
    return v ? calib::parseExtrinsicsValue(*v) : std::nullopt;
  }

 private slots:
  void initTestCase() {
    dir_ = std::make_unique<test::TempDir>("calibcontroller");
    NullJobContext job;
    // The light capture with the dataset's full-HD camera (at few frames per second): a 1 px
    // pick on the light 320 x 180 video is 6 px of the real camera, and left 4.2 cm.
    synth::SynthOptions o = synth::lightSynthOptions(6.0);
    o.videoWidth = 1920;
    o.videoHeight = 1080;
    o.fps = 5;
    seqDir_ = synth::generateCapture(o, dir_->path() / "seq", job).sequenceDir;
    seq_ = QString::fromStdString(seqDir_.string());
    truth_ = readTruth(seqDir_);
  }
  void cleanup() { w_.reset(); }

  void actionsMenuAndShortcuts() {
    open("actions.s4dproj");
    app::ActionRegistry* a = w_->actions();
    const std::pair<const char*, const char*> keys[] = {
        {"calib.pick", "Ctrl+K"},         {"calib.solve", "Ctrl+Shift+K"},
        {"calib.repick", "Alt+K"},        {"calib.delete", "Ctrl+Del"},
        {"calib.ground", "Ctrl+Shift+G"}, {"calib.imu", "Ctrl+Shift+W"}};
    auto* menu = w_->findChild<QMenu*>("calibrationMenu");
    QVERIFY(menu);
    for (const auto& [id, key] : keys) {
      QAction* action = a->action(id);
      QVERIFY2(action, id);
      QCOMPARE(action->shortcut(), QKeySequence(QString::fromLatin1(key)));
      QVERIFY(menu->actions().contains(action));
    }
    a->action("calib.pick")->trigger();
    QVERIFY(calib_->pickMode());
    QVERIFY(calib_->panel()->pickMode());
    a->action("calib.pick")->trigger();
    QVERIFY(!calib_->pickMode());
    // Outside pick mode clicks are ignored.
    emit w_->videoPane()->pixelPicked(10, 10);
    QVERIFY(!calib_->hasPendingPixel());
  }

  void picksSolveMatchesTruthAndHeadlessAndUndo() {
    open("pnp.s4dproj");
    UndoStack& undo = w_->project()->undoStack();
    w_->actions()->action("calib.pick")->trigger();
    const std::vector<Pick> picks = simulatePicks(12, 11);
    QCOMPARE(picks.size(), std::size_t(12));
    for (std::size_t i = 0; i < picks.size(); ++i) pickPair(picks[i], i % 2 == 0);
    QCOMPARE(calib_->session()->pairs().size(), std::size_t(12));
    QCOMPARE(undo.count(), std::size_t(12));  // one step per pair
    QCOMPARE(calib_->panel()->rowCount(), 12);
    for (const calib::CalibPair& p : calib_->session()->pairs()) QCOMPARE(p.lidarFrame, kFrame);

    // Undo removes the last pair, redo brings it back.
    w_->actions()->action("edit.undo")->trigger();
    QCOMPARE(calib_->session()->pairs().size(), std::size_t(11));
    QCOMPARE(calib_->panel()->rowCount(), 11);
    w_->actions()->action("edit.redo")->trigger();
    QCOMPARE(calib_->session()->pairs().size(), std::size_t(12));

    // Solve: one undo step, within the tolerances.
    const Eigen::Matrix4d datasetL2c = w_->reviewPanes()->overlayLidarToCamera();
    QSignalSpy solved(calib_, &app::CalibrationController::solved);
    w_->actions()->action("calib.solve")->trigger();
    QCOMPARE(solved.count(), 1);
    QCOMPARE(undo.count(), std::size_t(13));
    const auto e1 = stored();
    QVERIFY(e1);
    const Eigen::Isometry3d solvedL2c(e1->lidarToCamera);
    const double rotErr = calib::rotationErrorDeg(solvedL2c, truth_.lidarToCamera);
    const double transErr = calib::translationError(solvedL2c, truth_.lidarToCamera);
    std::printf(
        "GUI PnP, 12 pairs at 1 px: rotation error %.4f deg, translation %.4f m, RMS %.3f "
        "px\n",
        rotErr, transErr, e1->inlierRmsPx);
    // The bounds for 12 pairs picked at 1 px.
    QVERIFY(rotErr < 0.3);
    QVERIFY(transErr < 0.03);
    QCOMPARE(e1->pairs, 12);
    QCOMPARE(e1->inliers, 12);
    QVERIFY(calib_->panel()->solveSummary().contains("12 of 12"));
    QVERIFY(calib_->panel()->row(0).residual.endsWith("px"));
    // The overlays project with it at once.
    QCOMPARE(w_->reviewPanes()->overlayLidarToCamera(), e1->lidarToCamera);

    // The headless command on the same pairs gives the same numbers.
    const auto pairsFile = dir_->path() / "pairs.txt";
    {
      std::ofstream out(pairsFile);
      out << std::setprecision(17);
      for (const calib::CalibPair& p : calib_->session()->pairs())
        out << p.pixel.x() << " " << p.pixel.y() << " " << p.point.x() << " " << p.point.y() << " "
            << p.point.z() << "\n";
    }
    std::string out, err;
    QCOMPARE(cli::runNamedCommand("pnp",
                                  {seqDir_.string(), "--pairs", pairsFile.string(), "--frame",
                                   std::to_string(kFrame), "--json"},
                                  out, err),
             0);
    const auto j = nlohmann::json::parse(out);
    double maxDiff = 0;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c)
        maxDiff = std::max(maxDiff,
                           std::abs(j["lidar2cam"][r][c].get<double>() - e1->lidarToCamera(r, c)));
    std::printf("GUI vs headless pnp: max |difference| %.3g\n", maxDiff);
    QVERIFY(maxDiff < 1e-9);

    // A re-picked pair with a 40 px error is flagged after the next solve.
    const QString key = QString::fromStdString(calib_->session()->pairs()[3].key);
    QVERIFY(calib_->startRepick(key));
    QVERIFY(calib_->panel()->pickHint().contains("Re-picking"));
    Pick bad = picks[3];
    bad.u += 40;
    pickPair(bad, true);
    QCOMPARE(calib_->session()->pairs().size(), std::size_t(12));
    QCOMPARE(calib_->session()->find(key.toStdString())->pixel.x(), bad.u);
    QCOMPARE(calib_->panel()->row(3).residual, QString());  // not solved as it is now
    QVERIFY(calib_->solve());
    const calib::PnpResidual* res = calib_->lastSolve()->residualOf(key.toStdString());
    QVERIFY(res && res->outlier);
    QVERIFY(calib_->panel()->row(3).outlier);
    QCOMPARE(calib_->panel()->rowColour(3), QColor(230, 70, 60));
    QCOMPARE(stored()->inliers, 11);
    QVERIFY(calib::rotationErrorDeg(Eigen::Isometry3d(stored()->lidarToCamera),
                                    truth_.lidarToCamera) < 0.3);

    // Undo restores the previous extrinsics exactly, then the pair, then the first solve's
    // absence: the overlays go back to the dataset's lidar2cam.
    w_->actions()->action("edit.undo")->trigger();
    QCOMPARE(stored()->lidarToCamera, e1->lidarToCamera);
    QCOMPARE(w_->reviewPanes()->overlayLidarToCamera(), e1->lidarToCamera);
    w_->actions()->action("edit.undo")->trigger();
    QCOMPARE(calib_->session()->find(key.toStdString())->pixel.x(), picks[3].u);
    w_->actions()->action("edit.undo")->trigger();
    QVERIFY(!stored());
    QCOMPARE(w_->reviewPanes()->overlayLidarToCamera(), datasetL2c);

    // Delete is one undoable step too.
    w_->actions()->action("edit.redo")->trigger();  // the first solve again
    calib_->panel()->selectKey(key);
    w_->actions()->action("calib.delete")->trigger();
    QVERIFY(!calib_->session()->find(key.toStdString()));
    QCOMPARE(calib_->panel()->rowCount(), 11);
    w_->actions()->action("edit.undo")->trigger();
    QVERIFY(calib_->session()->find(key.toStdString()));
  }

  void tooFewAndCollinearPairsAreRefused() {
    open("bad.s4dproj");
    UndoStack& undo = w_->project()->undoStack();
    calib_->setPickMode(true);
    const std::vector<Pick> picks = simulatePicks(4, 5);
    for (const Pick& p : picks) pickPair(p, true);
    QCOMPARE(undo.count(), std::size_t(4));
    QVERIFY(!calib_->solve());
    QVERIFY2(calib_->panel()->status().contains("at least 6"),
             qPrintable(calib_->panel()->status()));
    QVERIFY(calib_->panel()->status().contains("nothing changed"));
    QCOMPARE(undo.count(), std::size_t(4));
    QVERIFY(!stored());
    // Eight picks along one line in the image and in space.
    for (const auto& p : std::vector<calib::CalibPair>(calib_->session()->pairs()))
      QVERIFY(calib_->deletePair(QString::fromStdString(p.key)));
    const std::size_t steps = undo.count();
    for (int i = 0; i < 8; ++i)
      pickPair({200.0 + 60 * i, 150.0 + 40 * i, QVector3D(2.0f + i, 1.0f + 0.5f * i, 0.2f)},
               i % 2 == 1);
    QCOMPARE(undo.count(), steps + 8);
    QVERIFY(!calib_->solve());
    QVERIFY2(calib_->panel()->status().contains("collinear"),
             qPrintable(calib_->panel()->status()));
    QCOMPARE(undo.count(), steps + 8);
    QVERIFY(!stored());
    // A NaN pick is refused, nothing stored.
    emit w_->videoPane()->pixelPicked(std::nan(""), 10);
    emit w_->sequenceView()->sceneLayers()->pointPicked(QVector3D(1, 2, 3), "scene map");
    QCOMPARE(undo.count(), steps + 8);
    QVERIFY(calib_->panel()->status().contains("not stored"));
    QVERIFY(!calib_->startRepick("no such pair"));
    QVERIFY(!calib_->deletePair(""));
  }

  void groundPlaneAndImuToWorld() {
    open("ground.s4dproj");
    UndoStack& undo = w_->project()->undoStack();
    QTRY_VERIFY_WITH_TIMEOUT(w_->sequenceView()->sceneLayers()->data(), 60000);
    QSignalSpy ground(calib_, &app::CalibrationController::groundStored);
    QSignalSpy groundFailed(calib_, &app::CalibrationController::groundFailed);
    w_->actions()->action("calib.ground")->trigger();
    QVERIFY(calib_->fittingGround());
    QVERIFY(!calib_->fitGround());  // one at a time
    QTRY_VERIFY_WITH_TIMEOUT(ground.count() + groundFailed.count() == 1, 60000);
    QCOMPARE(ground.count(), 1);
    QCOMPARE(undo.count(), std::size_t(1));
    const auto g = calib_->session()->ground();
    QVERIFY(g);
    std::printf("ground: normal (%.4f %.4f %.4f), tilt %.3f deg, height %.3f m, %d inliers\n",
                g->normal.x(), g->normal.y(), g->normal.z(), g->tiltDeg, g->height(), g->inliers);
    QVERIFY(g->normal.z() > 0.99);  // the generated world is Z-up
    QVERIFY(g->inliers > 100);
    QVERIFY(calib_->panel()->groundSummary().contains("inliers"));
    QVERIFY(calib_->setGroundHeight(g->height() + 0.05));
    QCOMPARE(calib_->session()->ground()->height(), g->height() + 0.05);
    QCOMPARE(undo.count(), std::size_t(2));
    w_->actions()->action("edit.undo")->trigger();
    QCOMPARE(calib_->session()->ground()->d, g->d);

    // The light sequence's performer jumps on the spot: the heading is not observable, and
    // the alignment is refused with the reason, nothing stored.
    const std::size_t steps = undo.count();
    QSignalSpy imu(calib_, &app::CalibrationController::imuStored);
    w_->actions()->action("calib.imu")->trigger();
    QCOMPARE(imu.count(), 0);
    QVERIFY2(calib_->panel()->status().contains("moves too little"),
             qPrintable(calib_->panel()->status()));
    QCOMPARE(undo.count(), steps);
    QVERIFY(!calib_->session()->imuWorld());
    QVERIFY(calib_->panel()->imuSummary().contains("No R_WI"));
  }
};

QTEST_MAIN(CalibrationControllerTest)
#include "test_calibration_controller.moc"
