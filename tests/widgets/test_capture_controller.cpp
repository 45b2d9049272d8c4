// The Capture menu offscreen on a raw capture (a light generated 5 s sequence with its labels,
// dataset_params, detections, scene map and IMU npz removed, one frame's pose and points
// moved 0.3 m): it opens with hints for what is missing; Convert BVH writes the npz and the
// IMU body appears; Detect people writes detections the sequence then finds (Ctrl+T tracks them);
// Build scene map writes the map and mesh and the scene layer loads it; Check trajectory stores
// review items for the moved frame (undoable); accepting the refined poses of a range is one undo
// step (the proposed pose takes the 0.3 m back out); a cancelled map build writes nothing; a
// corrupt BVH is an error naming the file. Then the rest of the raw capture's path: Write
// labels (Ctrl+Shift+L) makes the labels skeleton with the accepted refined pose; the Sync dock
// detects and fits the clocks on it; the labels are written again with the IMU clock; the Fit
// dock fits a short segment through the fit's one input path (the labels).
#include <QAction>
#include <QSignalSpy>
#include <QTest>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "app/project/project_session.h"
#include "app/window/action_registry.h"
#include "app/window/capture_controller.h"
#include "app/window/fit_controller.h"
#include "app/window/main_window.h"
#include "app/window/scene_layers_controller.h"
#include "app/window/sequence_view_controller.h"
#include "app/window/sync_controller.h"
#include "core/formats/trajectory_io.h"
#include "core/labels/labels.h"
#include "core/mapping/map_input.h"
#include "core/pipeline/scene_layer_data.h"
#include "core/pointcloud/pcd.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"
#include "core/project/undo_stack.h"
#include "core/sequence/sequence.h"
#include "core/synth/generator.h"
#include "core/synth/synth_options.h"
#include "test_support.h"
#include "widgets/timeline/playback_controller.h"

using namespace s4d;
namespace fs = std::filesystem;

namespace {
constexpr std::size_t kMovedFrame = 40;

// Moves frame `i` (pose and points) by 0.3 m in x, as a bad odometry pose would place it.
void moveFrame(const fs::path& seq, std::size_t i) {
  const fs::path trajFile = seq / "lidar_data" / "lidar_trajectory.txt";
  Trajectory traj = readSloperTrajectory(trajFile);
  const mapping::MapInput in = mapping::openSequenceMapInput(seq);
  PointCloud cloud = *in.frames->frame(i);
  for (auto& p : cloud.xyz) p.x() += 0.3f;
  const fs::path framePath = in.frames->entry(i).path;
  writePcd(framePath, cloud);
  traj[i].translation.x() += 0.3;
  writeSloperTrajectory(trajFile, traj);
}
}  // namespace

class CaptureControllerTest : public QObject {
  Q_OBJECT
  std::unique_ptr<test::TempDir> dir_;
  fs::path seq_;
  std::unique_ptr<app::MainWindow> w_;
  app::CaptureController* capture_ = nullptr;

  void open() {
    w_ = std::make_unique<app::MainWindow>();
    w_->setProjectFileOverride(QString::fromStdString((dir_->path() / "capture.s4dproj").string()));
    capture_ = w_->findChild<app::CaptureController*>();
    QVERIFY(capture_);
    capture_->setInteractive(false);
    w_->show();
    QSignalSpy loaded(w_->sequenceView()->sceneLayers(), &app::SceneLayersController::dataLoaded);
    w_->openSequence(QString::fromStdString(seq_.string()));
    QVERIFY(loaded.wait(120000));
    QVERIFY(w_->project());
  }

  // Waits for the step to finish and, for steps that write files, for the reopened sequence.
  void waitFinished(QSignalSpy& finished, bool reopens) {
    QSignalSpy loaded(w_->sequenceView()->sceneLayers(), &app::SceneLayersController::dataLoaded);
    QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 1, 240000);
    if (reopens) QVERIFY(loaded.count() > 0 || loaded.wait(120000));
  }

 private slots:
  void initTestCase() {
    dir_ = std::make_unique<test::TempDir>("capturecontroller");
    NullJobContext job;
    seq_ = synth::generateCapture(synth::lightSynthOptions(5.0), dir_->path() / "seq005_raw", job)
               .sequenceDir;
    const SequenceLayout l = discoverSequence(seq_);
    for (const fs::path& p : {l.labels, l.labelsMask, l.datasetParams, l.detectionsCoco,
                              l.detectionsMot, l.sceneMap, l.imuNpz})
      if (!p.empty()) fs::remove(p);
    fs::remove_all(l.groundTruthDir);
    moveFrame(seq_, kMovedFrame);
  }
  void cleanupTestCase() { w_.reset(); }

  void rawCaptureOpensWithHints() {
    open();
    const Sequence* seq = w_->sequenceView()->sequence();
    QVERIFY(seq->layout().labels.empty());
    QVERIFY(seq->lidarFrameCount() > 80);  // 5 s at 20 Hz
    const QStringList hints = capture_->hints();
    QCOMPARE(hints.size(), 4);
    QVERIFY2(hints.join("\n").contains("Capture > Detect people"), qPrintable(hints.join("\n")));
    QVERIFY(hints.join("\n").contains("Capture > Write labels"));
    QVERIFY(hints.join("\n").contains("Capture > Convert BVH to SMPL"));
    QVERIFY(w_->sequenceView()->sceneLayers()->data()->imu.empty());
    for (const char* id : {"capture.map", "capture.trajcheck", "capture.detect", "capture.bvh",
                           "capture.labels", "capture.acceptRefined"})
      QVERIFY2(w_->actions()->action(id) && !w_->actions()->action(id)->shortcut().isEmpty(), id);
    QCOMPARE(w_->actions()->action("capture.map")->shortcut(), QKeySequence(tr("Ctrl+Shift+M")));
  }

  void convertBvhShowsTheImuBody() {
    QSignalSpy finished(capture_, &app::CaptureController::stepFinished);
    w_->actions()->action("capture.bvh")->trigger();
    QVERIFY(capture_->runningJob() != 0);
    waitFinished(finished, true);
    QCOMPARE(finished.at(0).at(0).toString(), QString("bvh"));
    const fs::path npz = seq_ / "mocap_data" / "seq001_synth_second.npz";
    QVERIFY2(fs::exists(npz), npz.string().c_str());
    QCOMPARE(w_->sequenceView()->sequence()->layout().imuNpz, npz);
    const auto* data = w_->sequenceView()->sceneLayers()->data();
    QVERIFY(!data->imu.empty());
    QCOMPARE(data->imu.rowAt(0), 0);
    QCOMPARE(data->imu.rowAt(20), 100);  // 1 s into the LiDAR: the 100 Hz mocap's sample 100
    QCOMPARE(capture_->hints().size(), 3);
  }

  void detectPeopleWritesDetectionsTheTrackerFinds() {
    QSignalSpy finished(capture_, &app::CaptureController::stepFinished);
    QVERIFY(capture_->detectPeople(10));
    waitFinished(finished, true);
    const fs::path out = seq_ / "seq005_raw_detections_hog_mot.txt";
    QVERIFY(fs::exists(out));
    QVERIFY(fs::file_size(out) > 0);
    QCOMPARE(w_->sequenceView()->sequence()->layout().detectionsMot, out);
    // The Tracks dock's Ctrl+T tracks them into the project.
    QAction* track = w_->actions()->action("tracks.import");
    QVERIFY(track);
    track->trigger();
    QTRY_VERIFY_WITH_TIMEOUT(!w_->project()->store().tracks(annotation_kinds::kTrackBox).empty(),
                             120000);
  }

  void buildSceneMapLoadsTheNewMap() {
    QSignalSpy finished(capture_, &app::CaptureController::stepFinished);
    w_->playback()->setCurrentFrame(12);
    QVERIFY(capture_->buildSceneMap({0.1, true, 0.15, 4}));
    waitFinished(finished, true);
    const fs::path map = seq_ / "lidar_data" / "seq005_raw_map.pcd";
    QVERIFY(fs::exists(map));
    QVERIFY(fs::exists(seq_ / "lidar_data" / "seq005_raw_mesh.ply"));
    QVERIFY(readPcd(map).cloud.size() > 1000);
    QCOMPARE(w_->sequenceView()->sequence()->layout().sceneMap, map);
    QVERIFY(w_->sequenceView()->sceneLayers()->data()->sceneLod);
    QTRY_COMPARE(w_->playback()->currentFrame(), 12);  // the playhead stays
    QCOMPARE(capture_->hints().size(), 1);             // the labels are still to write
    QVERIFY(capture_->hints().at(0).contains("Write labels"));
  }

  void cancelledMapBuildWritesNothing() {
    const fs::path map = seq_ / "lidar_data" / "seq005_raw_map.pcd";
    const auto before = fs::last_write_time(map);
    capture_->setConfirmOverwrite([](const QString&) { return true; });
    QSignalSpy failed(capture_, &app::CaptureController::stepFailed);
    QVERIFY(capture_->buildSceneMap({0.05, true, 0.08, 1}));
    capture_->cancelRunning();
    QTRY_VERIFY_WITH_TIMEOUT(failed.count() == 1, 120000);
    QCOMPARE(failed.at(0).at(2).toBool(), true);  // cancelled
    QCOMPARE(capture_->runningJob(), 0);
    QVERIFY(fs::last_write_time(map) == before);
    capture_->setConfirmOverwrite({});
  }

  void existingOutputIsNotReplacedUnasked() {
    QSignalSpy failed(capture_, &app::CaptureController::stepFailed);
    QCOMPARE(capture_->convertBvh(), 0);  // non-interactive, no confirmation: refused
    QCOMPARE(failed.count(), 1);
    QVERIFY(failed.at(0).at(1).toString().contains("exists"));
  }

  void checkTrajectoryStoresReviewItemsUndoably() {
    QSignalSpy finished(capture_, &app::CaptureController::stepFinished);
    mapping::TrajectoryCheckOptions o;
    o.stride = 4;
    o.endFrame = 60;
    QVERIFY(capture_->checkTrajectory(o));
    waitFinished(finished, false);
    ProjectStore& store = w_->project()->store();
    const auto items = store.list(annotation_kinds::kReviewItem, "trajcheck/");
    QVERIFY2(!items.empty(), qPrintable(finished.at(0).at(1).toString()));
    QVERIFY(store.get(annotation_kinds::kReviewItem, "trajcheck/" + std::to_string(kMovedFrame)));
    QVERIFY(store.get(annotation_kinds::kTrajRefined, std::to_string(kMovedFrame)));
    QVERIFY(w_->project()->undo());
    QVERIFY(store.list(annotation_kinds::kReviewItem, "trajcheck/").empty());
    QVERIFY(w_->project()->redo());
    QVERIFY(!store.list(annotation_kinds::kReviewItem, "trajcheck/").empty());
  }

  void acceptRefinedPosesOfTheLoopRange() {
    ProjectStore& store = w_->project()->store();
    const std::string key = std::to_string(kMovedFrame);
    auto state = [&] {
      const auto j = nlohmann::json::parse(*store.get(annotation_kinds::kTrajRefined, key));
      return QString::fromStdString(j["state"].get<std::string>());
    };
    w_->playback()->setLoopRange(0, 10);  // holds no proposal for the moved frame
    w_->actions()->action("capture.acceptRefined")->trigger();
    QCOMPARE(state(), QString("proposed"));
    w_->playback()->setLoopRange(30, 50);
    QVERIFY(w_->actions()->action("capture.acceptRefined"));
    const int undoBefore = static_cast<int>(w_->project()->undoStack().index());
    QVERIFY(capture_->acceptRefinedInLoop() >= 1);
    QCOMPARE(state(), QString("accepted"));
    QCOMPARE(static_cast<int>(w_->project()->undoStack().index()), undoBefore + 1);
    // The refined pose takes the 0.3 m back out of the moved frame.
    const auto& given = w_->sequenceView()->sequence()->lidarTrajectory();
    const auto pose =
        nlohmann::json::parse(*store.get(annotation_kinds::kTrajRefined, key))["pose"];
    QVERIFY2(std::abs(pose[0].get<double>() - (given[kMovedFrame].translation.x() - 0.3)) < 0.1,
             qPrintable(QString::fromStdString(pose.dump())));
    QVERIFY(w_->project()->undo());
    QCOMPARE(state(), QString("proposed"));
  }

  // Ctrl+Shift+L before the sync: the skeleton with the accepted refined pose of the moved
  // frame, the mocap taken to start with the first LiDAR frame; the sequence is no longer raw.
  void writeLabelsMakesTheSkeleton() {
    QVERIFY(capture_->acceptRefined(int(kMovedFrame), int(kMovedFrame)) == 1);
    QSignalSpy finished(capture_, &app::CaptureController::stepFinished);
    w_->actions()->action("capture.labels")->trigger();
    QVERIFY(capture_->runningJob() != 0);
    waitFinished(finished, true);
    const QString message = finished.at(0).at(1).toString();
    QVERIFY2(message.contains("not synced"), qPrintable(message));
    const fs::path file = seq_ / "seq005_raw_labels.pkl";
    QCOMPARE(w_->sequenceView()->sequence()->layout().labels, file);
    QVERIFY(capture_->hints().isEmpty());
    const labels::Labels L = labels::readLabels(file);
    const auto& given = w_->sequenceView()->sequence()->lidarTrajectory();
    QCOMPARE(L.frameNum.size(), given.size());
    QVERIFY(std::abs(L.firstPerson.lidarTraj[kMovedFrame][1] -
                     (given[kMovedFrame].translation.x() - 0.3)) < 0.1);
    QVERIFY(L.secondPerson.pointFrame.size() > L.frameNum.size() / 2);
    QVERIFY(!w_->sequenceView()->sceneLayers()->data()->imu.empty());
  }

  // The Sync dock works on the skeleton: jumps detected, accepted, the clocks fitted and
  // stored; writing the labels again takes the IMU clock.
  void syncThenWriteLabelsAgain() {
    auto* sync = w_->findChild<app::SyncController*>();
    QVERIFY(sync);
    QSignalSpy ready(sync, &app::SyncController::suggestionsReady);
    QVERIFY(sync->detectSuggestions());
    QVERIFY(ready.wait(240000));
    QVERIFY2(ready.at(0).at(0).toInt() > 0, "no sync suggestions");
    QVERIFY(sync->acceptAll());
    QVERIFY(sync->fitClocks());
    ProjectStore& store = w_->project()->store();
    const auto mocap = store.get(annotation_kinds::kClockModel, "mocap");
    QVERIFY2(mocap, "no IMU clock stored");
    // The generator's IMU clock: t_lidar = (1 + drift) t_imu + lidarStart + imuOffset.
    const double t0 = w_->sequenceView()->sequence()->lidarTimes().front();
    const auto clock = nlohmann::json::parse(*mocap);
    const double offset = clock["offset"].get<double>() - t0;
    QVERIFY2(std::abs(offset - synth::lightSynthOptions(5.0).imuOffset) < 0.05,
             qPrintable(QString::fromStdString(mocap->substr(0, 200))));

    capture_->setConfirmOverwrite([](const QString&) { return true; });
    QSignalSpy finished(capture_, &app::CaptureController::stepFinished);
    QVERIFY(capture_->writeLabels());
    waitFinished(finished, true);
    capture_->setConfirmOverwrite({});
    const QString message = finished.at(0).at(1).toString();
    QVERIFY2(message.contains("(synced)"), qPrintable(message));
  }

  // The Fit dock fits a short segment of the raw capture (loadFitInput reads the skeleton).
  void fitAShortSegment() {
    auto* fitter = w_->findChild<app::FitController*>();
    QVERIFY(fitter);
    QSignalSpy stored(fitter, &app::FitController::fitStored);
    QSignalSpy failed(fitter, &app::FitController::fitFailed);
    QVERIFY(fitter->fitFrames(30, 39));
    QTRY_VERIFY_WITH_TIMEOUT(stored.count() + failed.count() > 0, 240000);
    QVERIFY2(failed.isEmpty(), failed.isEmpty() ? "" : qPrintable(failed.at(0).at(0).toString()));
    QCOMPARE(fitter->summaries().size(), std::size_t(1));
    QCOMPARE(fitter->summaries()[0].first, 30);
    QCOMPARE(fitter->summaries()[0].last, 39);
    QVERIFY(fitter->summaries()[0].finalLoss <= fitter->summaries()[0].initialLoss);
  }

  void corruptBvhIsAnErrorNamingTheFile() {
    const fs::path bvh = w_->sequenceView()->sequence()->layout().mocapBvh;
    std::ofstream(bvh, std::ios::trunc) << "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n";
    capture_->setConfirmOverwrite([](const QString&) { return true; });
    QSignalSpy failed(capture_, &app::CaptureController::stepFailed);
    QVERIFY(capture_->convertBvh());
    QTRY_VERIFY_WITH_TIMEOUT(failed.count() == 1, 60000);
    QCOMPARE(failed.at(0).at(2).toBool(), false);
    const QString message = failed.at(0).at(1).toString();
    QVERIFY2(message.contains(QString::fromStdString(bvh.filename().string())),
             qPrintable(message));
  }
};

QTEST_MAIN(CaptureControllerTest)
#include "test_capture_controller.moc"
