// Evaluation and export in the studio, offscreen on a generated sequence whose project holds
// an accepted fit and a calibration: File > Export writes the files and refuses a non-empty
// folder unless confirmed; the Evaluation dock's statistics equal `--headless eval --json` on
// the same project; the overlays project with the project's calib.intrinsics/extrinsics; the
// foot-height plot carries the mocap npz's 100 Hz samples; the accepted fit is a third body.
#include <QAction>
#include <QApplication>
#include <QSignalSpy>
#include <QTest>
#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../core/commands/command_runner.h"
#include "app/project/project_session.h"
#include "core/base/file_util.h"
#include "app/window/action_registry.h"
#include "app/window/evaluation_controller.h"
#include "app/window/export_controller.h"
#include "app/window/main_window.h"
#include "app/window/review_panes_controller.h"
#include "app/window/scene_layers_controller.h"
#include "app/window/sequence_view_controller.h"
#include "core/labels/labels.h"
#include "core/mocap/bvh_to_smpl.h"
#include "core/overlay/overlay_projection.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"
#include "core/sequence/sequence.h"
#include "core/sequence/sequence_layout.h"
#include "core/synth/generator.h"
#include "core/synth/synth_options.h"
#include "test_support.h"
#include "widgets/layers/body_mesh_layer.h"
#include "widgets/layers/trajectory_layer.h"
#include "widgets/panels/metrics_table_panel.h"
#include "widgets/panels/plot_panel.h"
#include "widgets/timeline/playback_controller.h"
#include "widgets/video/video_pane.h"

using namespace s4d;
namespace ak = annotation_kinds;

namespace {
constexpr int kFitFirst = 5, kFitLast = 24;  // label frames of the accepted segment
const Eigen::Vector3d kFitShift(0.05, -0.03, 0.0);
}  // namespace

class EvalExportTest : public QObject {
  Q_OBJECT
  std::unique_ptr<test::TempDir> dir_;
  std::filesystem::path seq_, project_;
  CameraIntrinsics storedCamera_;
  Eigen::Matrix4d storedLidarToCamera_;
  std::unique_ptr<app::MainWindow> w_;

  void open() {
    w_ = std::make_unique<app::MainWindow>();
    w_->setProjectFileOverride(QString::fromStdString(project_.string()));
    w_->show();
    QSignalSpy extras(w_->reviewPanes(), &app::ReviewPanesController::extrasLoaded);
    QSignalSpy layers(w_->sequenceView()->sceneLayers(), &app::SceneLayersController::dataLoaded);
    w_->openSequence(QString::fromStdString(seq_.string()));
    QVERIFY(extras.wait(60000));
    QVERIFY(layers.count() > 0 || layers.wait(60000));
    QVERIFY(w_->project());
  }
  app::ExportController* exporter() const { return w_->findChild<app::ExportController*>(); }
  app::EvaluationController* evaluation() const {
    return w_->findChild<app::EvaluationController*>();
  }

 private slots:
  void initTestCase() {
    dir_ = std::make_unique<test::TempDir>("evalexport");
    synth::SynthOptions o = synth::lightSynthOptions(6.0);
    o.lidarBeams = 16;
    o.lidarColumns = 256;
    NullJobContext job;
    seq_ = synth::generateCapture(o, dir_->path() / "seq", job).sequenceDir;
    // The project: an accepted fit (the IMU motion shifted) and a calibration that differs
    // from the dataset's (fx + 40 px, the camera 0.2 m further right).
    const labels::Labels lab = labels::readLabels(discoverSequence(seq_).labels);
    QVERIFY(lab.rgbInfo.has_value());
    storedCamera_ = lab.rgbInfo->camera;
    storedCamera_.fx += 40;
    storedLidarToCamera_ = lab.rgbInfo->lidarToCamera;
    storedLidarToCamera_(0, 3) += 0.2;
    project_ = dir_->path() / "studio.s4dproj";
    ProjectStore store(project_);
    nlohmann::json poses = nlohmann::json::array(), trans = nlohmann::json::array();
    const SmplMotion& m = lab.secondPerson.motion;
    QVERIFY(m.poses.size() > kFitLast);
    for (int f = kFitFirst; f <= kFitLast; ++f) {
      poses.push_back(m.poses[f]);
      const Eigen::Vector3d t = m.trans[f] + kFitShift;
      trans.push_back({t.x(), t.y(), t.z()});
    }
    store.put(ak::kFitMotion, "seg1",
              nlohmann::json{{"first", kFitFirst},
                             {"last", kFitLast},
                             {"poses", poses},
                             {"trans", trans},
                             {"betas", m.betas},
                             {"method", "joint"}}
                  .dump());
    store.put(ak::kFitResult, "seg1", R"({"state": "accepted"})");
    const auto& k = storedCamera_;
    store.put(ak::kIntrinsics, "camera",
              nlohmann::json{{"fx", k.fx},
                             {"fy", k.fy},
                             {"cx", k.cx},
                             {"cy", k.cy},
                             {"width", k.width},
                             {"height", k.height},
                             {"dist", k.dist}}
                  .dump());
    std::vector<double> l2c;
    for (int i = 0; i < 16; ++i) l2c.push_back(storedLidarToCamera_(i / 4, i % 4));
    store.put(ak::kExtrinsics, "lidar2cam", nlohmann::json{{"matrix", l2c}}.dump());
  }
  void cleanup() { w_.reset(); }

  void evaluationEqualsHeadlessEval() {
    // Headless first: the studio holds the project's lock while it is open.
    std::string out, err;
    QCOMPARE(cli::runNamedCommand("eval",
                                  {seq_.string(), "--reference", "ground_truth", "--project",
                                   project_.string(), "--json"},
                                  out, err),
             0);
    const auto headless = nlohmann::json::parse(out);
    // Without the project the estimate is the IMU motion alone: other numbers.
    QCOMPARE(cli::runNamedCommand("eval", {seq_.string(), "--reference", "ground_truth", "--json"},
                                  out, err),
             0);
    const auto imuOnly = nlohmann::json::parse(out);
    QVERIFY(std::abs(imuOnly["g_mpjpe"].get<double>() - headless["g_mpjpe"].get<double>()) > 1.0);
    open();
    auto* ev = evaluation();
    QVERIFY(ev);
    ev->setShowErrors(false);
    QSignalSpy done(ev, &app::EvaluationController::evaluated);
    w_->actions()->action("review.evaluate")->trigger();
    QVERIFY(done.wait(60000));
    const auto& rows = ev->summaryPanel()->rows();
    QCOMPARE(rows.size(), std::size_t(5));
    const std::pair<const char*, nlohmann::json> expected[] = {
        {"MPJPE", headless["joint_statistics"]["mpjpe"]},
        {"PA-MPJPE", headless["joint_statistics"]["pa_mpjpe"]},
        {"G-MPJPE", headless["joint_statistics"]["g_mpjpe"]},
        {"ATE", headless["ate"]},
        {"RPE", headless["rpe"]}};
    const char* stats[] = {"rmse", "mean", "median", "std", "min", "max"};
    for (std::size_t r = 0; r < 5; ++r) {
      QCOMPARE(rows[r].name, QString(expected[r].first));
      for (std::size_t c = 0; c < 6; ++c) {
        const double want = expected[r].second[stats[c]].get<double>();
        QVERIFY2(std::abs(rows[r].values[c] - want) <= 1e-9 * std::max(1.0, std::abs(want)),
                 qPrintable(QString("%1 %2: %3 vs headless %4")
                                .arg(rows[r].name, stats[c])
                                .arg(rows[r].values[c], 0, 'g', 17)
                                .arg(want, 0, 'g', 17)));
      }
    }
    QCOMPARE(rows[0].values[1], headless["mpjpe"].get<double>());
    // Curves on the plot panel at the paired frames' LiDAR times.
    const auto* joints = w_->reviewPanes()->plotPanel()->plot("eval.joints");
    QVERIFY(joints);
    QCOMPARE(joints->curves.size(), std::size_t(3));
    const std::size_t paired = headless["frames"]["paired"].get<std::size_t>();
    QCOMPARE(joints->curves[0].values.size(), paired);
    const auto& lidarTimes = w_->sequenceView()->sequence()->lidarTimes();
    QCOMPARE(joints->curves[0].times.front(), lidarTimes.front());
    QVERIFY(w_->reviewPanes()->plotPanel()->plot("eval.ate"));
    // The performer's trajectory is coloured by the error, with its colour bar.
    auto* traj = w_->sequenceView()->sceneLayers()->performerTrajectory();
    QVERIFY(traj->hasScalars());
    // A sequence without ground truth: a clear refusal, no job.
    QSignalSpy failed(ev, &app::EvaluationController::evaluationFailed);
    QCOMPARE(ev->evaluate(QString::fromStdString((dir_->path() / "missing.npz").string())) > 0,
             true);
    QVERIFY(failed.wait(30000));
    QVERIFY(failed.front().front().toString().contains("missing.npz"));
  }

  void acceptedFitIsAThirdBody() {
    open();
    auto* layers = w_->sequenceView()->sceneLayers();
    QTRY_VERIFY_WITH_TIMEOUT(layers->hasAcceptedFit(), 10000);
    QCOMPARE(layers->fittedBody()->name(), QString("fitted (accepted)"));
    const pipeline::SceneLayerData* data = layers->data();
    // A LiDAR frame inside the segment: the fitted body is the IMU body moved by the shift.
    int frame = -1;
    for (int f = 0; f < static_cast<int>(data->imu.row.size()); ++f)
      if (data->imu.row[f] == kFitFirst + 3) frame = f;
    QVERIFY(frame >= 0);
    w_->playback()->setCurrentFrame(frame);
    QTRY_COMPARE_WITH_TIMEOUT(layers->fittedBody()->frame(), frame, 10000);
    QCOMPARE(layers->imuBody()->frame(), frame);
    // Outside the segment there is no fitted body.
    int outside = -1;
    for (int f = 0; f < static_cast<int>(data->imu.row.size()); ++f)
      if (data->imu.row[f] == kFitLast + 5) outside = f;
    QVERIFY(outside >= 0);
    w_->playback()->setCurrentFrame(outside);
    QTRY_COMPARE_WITH_TIMEOUT(layers->imuBody()->frame(), outside, 10000);
    QVERIFY(layers->fittedBody()->frame() != outside);
  }

  void overlayUsesTheProjectCalibration() {
    open();
    auto* panes = w_->reviewPanes();
    QVERIFY(panes->overlayCamera().has_value());
    QCOMPARE(panes->overlayCamera()->fx, storedCamera_.fx);
    QVERIFY(panes->overlayLidarToCamera().isApprox(storedLidarToCamera_));
    const auto* in = panes->extras()->overlay.get();
    QVERIFY(in && in->camera);
    QVERIFY(in->camera->fx != storedCamera_.fx);  // the dataset's differs
    int frame = -1;
    for (std::size_t f = 0; f < in->performerPoints.size() && frame < 0; ++f)
      if (in->performerPoints[f].size() > 20) frame = static_cast<int>(f);
    QVERIFY(frame >= 0);
    overlay::OverlayLayers l;
    l.boxes = l.skeletons = false;
    l.performerPoints = true;
    panes->setLayers(l);
    w_->playback()->setCurrentFrame(frame);
    QTRY_VERIFY_WITH_TIMEOUT(panes->overlayLidarFrame() == frame && w_->videoPane()->overlay() &&
                                 w_->videoPane()->overlay()->lidarFrame == frame,
                             10000);
    const auto& got = w_->videoPane()->overlay()->performerPoints;
    QVERIFY(!got.empty());
    // Each drawn pixel is the stored camera's projection of a performer point (p_cam =
    // lidar2cam * world2lidar * p), not the dataset camera's.
    const TimedPose& pose = in->lidarTrajectory[static_cast<std::size_t>(frame)];
    const overlay::OverlayCamera stored(storedCamera_,
                                        overlay::worldToCamera(pose, storedLidarToCamera_));
    const overlay::OverlayCamera dataset(*in->camera,
                                         overlay::worldToCamera(pose, in->lidarToCamera));
    const auto& pts = in->performerPoints[static_cast<std::size_t>(frame)];
    auto nearest = [&](const overlay::OverlayCamera& cam, const Eigen::Vector2f& px) {
      double best = 1e9;
      for (const auto& p : pts)
        if (auto uv = cam.project(p.cast<double>()))
          best = std::min(best, (uv->cast<float>() - px).norm() * 1.0);
      return best;
    };
    double worstStored = 0, sumDataset = 0;
    for (const auto& p : got) {
      worstStored = std::max(worstStored, nearest(stored, p.pixel));
      sumDataset += nearest(dataset, p.pixel);
    }
    QVERIFY2(worstStored < 1e-3, qPrintable(QString::number(worstStored)));
    QVERIFY(sumDataset / got.size() > 2.0);  // the dataset camera puts them elsewhere
  }

  void footPlotHasTheMocapRate() {
    open();
    const auto* feet = w_->reviewPanes()->plotPanel()->plot("imu.feet");
    QVERIFY(feet && feet->curves.size() == 2);
    const SmplMotion npz = mocap::readSmplMotionNpz(discoverSequence(seq_).imuNpz);
    QCOMPARE(npz.framerate, 100.0);
    const auto& t = feet->curves[0].times;
    QCOMPARE(t.size(), npz.poses.size());
    // 100 Hz on master time: 10 ms apart (the clock model's drift is tiny).
    const double step = (t.back() - t.front()) / double(t.size() - 1);
    QVERIFY2(std::abs(step - 0.01) < 1e-4, qPrintable(QString::number(step)));
    // Far more samples than the LiDAR frames (20 Hz).
    QVERIFY(t.size() > 4 * w_->sequenceView()->sequence()->lidarFrameCount());
  }

  void exportWritesFilesAndRefusesANonEmptyFolder() {
    open();
    auto* ex = exporter();
    QVERIFY(ex);
    QVERIFY(w_->actions()->action("file.export"));
    QCOMPARE(w_->actions()->action("file.export")->shortcut(), QKeySequence("Ctrl+E"));
    ex->setShowResults(false);
    int asked = 0;
    bool answer = false;
    ex->setConfirmOverwrite([&](const QString&) {
      ++asked;
      return answer;
    });
    const QString out = QString::fromStdString((dir_->path() / "export").string());
    ExportOptions options;
    options.video.maxFrames = 8;
    QSignalSpy finished(ex, &app::ExportController::exportFinished);
    QSignalSpy failed(ex, &app::ExportController::exportFailed);
    QVERIFY(ex->startExport(out, ExportParts{}, options) > 0);
    QVERIFY(finished.wait(120000));
    QCOMPARE(asked, 0);
    const QStringList files = finished.front().front().toStringList();
    const std::string name = w_->sequenceView()->sequence()->name();
    for (const std::string suffix : {"_labels.pkl", "_tracks.txt", "_sensor.tum", "_performer.tum",
                                     "_overlay.mp4", "_report.json", "_report.html"}) {
      const auto path = dir_->path() / "export" / (name + suffix);
      QVERIFY2(std::filesystem::is_regular_file(path), path.c_str());
      QVERIFY(files.contains(QString::fromStdString(path.string())));
    }
    // The exported labels carry the accepted fit (opt_trans shifted) from the project.
    const labels::Labels exported =
        labels::readLabels(dir_->path() / "export" / (name + "_labels.pkl"));
    const labels::Labels original = labels::readLabels(discoverSequence(seq_).labels);
    QVERIFY(exported.secondPerson.optTrans && exported.secondPerson.optTrans->size() > kFitLast);
    QVERIFY(((*exported.secondPerson.optTrans)[kFitFirst] -
             original.secondPerson.motion.trans[kFitFirst] - kFitShift)
                .norm() < 1e-9);
    // The report names the studio's project, not the snapshot the worker read.
    const auto report = nlohmann::json::parse(
        readFileText(dir_->path() / "export" / (name + "_report.json")));
    QCOMPARE(std::filesystem::weakly_canonical(report["project"].get<std::string>()),
             std::filesystem::weakly_canonical(project_));
    // Not empty any more: refused unless the user agrees.
    const auto before =
        std::filesystem::last_write_time(dir_->path() / "export" / (name + "_tracks.txt"));
    QCOMPARE(ex->startExport(out, ExportParts::parse("tracks"), {}), 0);
    QCOMPARE(asked, 1);
    QVERIFY(std::filesystem::last_write_time(dir_->path() / "export" / (name + "_tracks.txt")) ==
            before);
    answer = true;
    finished.clear();
    QVERIFY(ex->startExport(out, ExportParts::parse("tracks"), {}) > 0);
    QCOMPARE(asked, 2);
    QVERIFY(finished.wait(60000));
    QCOMPARE(finished.front().front().toStringList().size(), 1);
    // A file where the folder should be: the error names it.
    const auto blocker = dir_->path() / "not_a_folder";
    std::ofstream(blocker) << "x";
    answer = true;
    QVERIFY(ex->startExport(QString::fromStdString(blocker.string()), ExportParts::parse("tracks"),
                            {}) > 0);
    QVERIFY(failed.wait(60000));
    QVERIFY(failed.front().front().toString().contains("not_a_folder"));
    QVERIFY(!failed.front().back().toBool());
  }
};

QTEST_MAIN(EvalExportTest)
#include "test_eval_export.moc"
