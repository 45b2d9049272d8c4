// The sync controller offscreen on a light generated sequence: detection on the job runner,
// accept all (one undo step), fit clocks (the lanes follow the project's clocks), K marks a
// peak at the playhead on the selected lane, a dragged peak moves, delete, a cancelled
// detection, and Ctrl+Z undoing every step back to an empty project.
#include <QAction>
#include <QSignalSpy>
#include <QTest>

#include "app/project/project_session.h"
#include "app/window/action_registry.h"
#include "app/window/main_window.h"
#include "app/window/review_panes_controller.h"
#include "app/window/sequence_view_controller.h"
#include "app/window/sync_controller.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"
#include "core/project/undo_stack.h"
#include "core/synth/generator.h"
#include "core/synth/synth_options.h"
#include "test_support.h"
#include "widgets/panels/sync_panel.h"
#include "widgets/timeline/playback_controller.h"
#include "widgets/timeline/timeline_widget.h"

using namespace s4d;

class SyncControllerTest : public QObject {
  Q_OBJECT
  std::unique_ptr<test::TempDir> dir_;
  QString seq_;
  std::unique_ptr<app::MainWindow> w_;
  app::SyncController* sync_ = nullptr;

  void open(const char* projectName) {
    w_ = std::make_unique<app::MainWindow>();
    w_->setProjectFileOverride(QString::fromStdString((dir_->path() / projectName).string()));
    sync_ = w_->findChild<app::SyncController*>();
    if (!sync_) sync_ = new app::SyncController(w_.get());
    w_->show();
    QSignalSpy extras(w_->reviewPanes(), &app::ReviewPanesController::extrasLoaded);
    w_->openSequence(seq_);
    QVERIFY(extras.wait(60000));
    QVERIFY(w_->project());
    QVERIFY(sync_->session());
  }
  std::size_t peakCount() {
    return w_->project()->store().list(annotation_kinds::kSyncPeak).size();
  }

 private slots:
  void initTestCase() {
    dir_ = std::make_unique<test::TempDir>("synccontroller");
    NullJobContext job;
    seq_ = QString::fromStdString(
        synth::generateCapture(synth::lightSynthOptions(6.0), dir_->path() / "seq", job)
            .sequenceDir.string());
  }
  void cleanup() { w_.reset(); }

  void detectAcceptFitMarkDragDeleteAndUndoAll() {
    open("sync.s4dproj");
    app::ActionRegistry* a = w_->actions();
    QCOMPARE(a->action("sync.mark")->shortcut(), QKeySequence(Qt::Key_K));
    QVERIFY(a->action("sync.detect") && a->action("sync.fit") && a->action("sync.acceptAll"));
    QVERIFY(a->action("sync.delete"));

    // Detection runs on the job runner and fills the panel with suggestions.
    QSignalSpy ready(sync_, &app::SyncController::suggestionsReady);
    a->action("sync.detect")->trigger();
    QVERIFY(sync_->detecting());
    QVERIFY(ready.wait(60000));
    const int suggested = ready.front().front().toInt();
    QVERIFY(suggested >= 3);  // at least a jump in LiDAR, video and IMU
    QCOMPARE(sync_->panel()->rowCount(), suggested);
    QCOMPARE(sync_->panel()->row(0).source, QString("suggestion"));

    // Accept all: one undo step storing every suggestion.
    UndoStack& undo = w_->project()->undoStack();
    const std::size_t steps0 = undo.count();
    a->action("sync.acceptAll")->trigger();
    QCOMPARE(undo.count(), steps0 + 1);
    QCOMPARE(peakCount(), std::size_t(suggested));
    QVERIFY(sync_->session()->suggestions().empty());

    // Fit clocks: sync.clock stored, the lanes and the video pane follow it.
    QSignalSpy stored(sync_, &app::SyncController::clocksStored);
    a->action("sync.fit")->trigger();
    QCOMPARE(stored.count(), 1);
    QCOMPARE(undo.count(), steps0 + 2);
    QVERIFY(sync_->currentFit().mocap.fit);
    QVERIFY(w_->project()->store().get(annotation_kinds::kClockModel, "mocap"));
    QTRY_COMPARE(w_->sequenceView()->streamClocks().imu.source, std::string("project"));
    const double imuOffset = sync_->currentFit().mocap.fit->clock.segments[0].model.offset;
    QCOMPARE(w_->sequenceView()->streamClocks().imu.model.segments[0].model.offset, imuOffset);
    // Residuals of the matched peaks are listed.
    bool residualShown = false;
    for (int i = 0; i < sync_->panel()->rowCount(); ++i)
      residualShown = residualShown || sync_->panel()->row(i).residual.endsWith("ms");
    QVERIFY(residualShown);
    QVERIFY(sync_->panel()->clockSummary().contains("IMU: offset"));

    // K on the selected video lane: a manual rgb peak at the playhead's video time.
    ui::TimelineWidget* tl = w_->timeline();
    QTRY_VERIFY(tl->laneIndex("video") >= 0);
    tl->setSelectedLane(tl->laneIndex("video"));
    w_->playback()->setCurrentFrame(30);
    const double master = tl->playheadTime();
    const std::size_t before = peakCount();
    a->action("sync.mark")->trigger();
    QCOMPARE(peakCount(), before + 1);
    const QString key = sync_->panel()->selectedId();
    QVERIFY(key.startsWith("rgb/"));
    const auto* marked = sync_->session()->find(key.toStdString());
    QVERIFY(marked);
    QCOMPARE(marked->source, std::string("manual"));
    QVERIFY(std::abs(w_->sequenceView()->streamClocks().video.model.toMaster(marked->time) -
                     master) < 1e-6);

    // Dragging the first LiDAR peak on its lane moves it (master clock = its own clock).
    QTRY_VERIFY(tl->laneIndex("peaks.lidar") >= 0);
    const auto& lane = tl->lanes()[static_cast<std::size_t>(tl->laneIndex("peaks.lidar"))];
    QVERIFY(!lane.instants.empty());
    const double target = lane.instants.front() + 0.05;
    emit tl->instantDragged("peaks.lidar", 0, target);
    const QString movedKey = sync_->panel()->selectedId();
    QVERIFY(movedKey.startsWith("lidar/"));
    QCOMPARE(sync_->session()->find(movedKey.toStdString())->time, target);
    QCOMPARE(sync_->session()->find(movedKey.toStdString())->source, std::string("manual"));

    // Delete the selected peak.
    const std::size_t beforeDelete = peakCount();
    a->action("sync.delete")->trigger();
    QCOMPARE(peakCount(), beforeDelete - 1);
    QVERIFY(!sync_->session()->find(movedKey.toStdString()));

    // Every step undoes: delete, drag, mark, fit, accept.
    for (int i = 0; i < 5; ++i) a->action("edit.undo")->trigger();
    QCOMPARE(peakCount(), std::size_t(0));
    QVERIFY(!w_->project()->store().get(annotation_kinds::kClockModel, "mocap"));
    QTRY_VERIFY(w_->sequenceView()->streamClocks().imu.source != "project");
    QCOMPARE(sync_->panel()->rowCount(), 0);
  }

  void refusalsAndCancel() {
    open("sync2.s4dproj");
    // No lane that is a stream: K refuses with a reason.
    ui::TimelineWidget* tl = w_->timeline();
    QTRY_VERIFY(tl->laneIndex("bookmarks") >= 0);
    tl->setSelectedLane(tl->laneIndex("bookmarks"));
    QVERIFY(!sync_->markAtPlayhead());
    QVERIFY(sync_->panel()->status().contains("lane"));
    QVERIFY(!sync_->acceptAll());  // nothing suggested yet
    QVERIFY(!sync_->fitClocks());  // no peaks
    QVERIFY(sync_->panel()->status().contains("Cannot fit"));
    QCOMPARE(w_->project()->undoStack().count(), std::size_t(0));
    // A cancelled detection stores nothing and frees the controller.
    QSignalSpy failed(sync_, &app::SyncController::detectionFailed);
    QSignalSpy ready(sync_, &app::SyncController::suggestionsReady);
    QVERIFY(sync_->detectSuggestions());
    QVERIFY(!sync_->detectSuggestions());  // one at a time
    sync_->cancelDetection();
    QTRY_VERIFY_WITH_TIMEOUT(failed.count() + ready.count() == 1, 60000);
    QVERIFY(!sync_->detecting());
    if (failed.count()) QVERIFY(failed.front().at(1).toBool());
    QCOMPARE(peakCount(), std::size_t(0));
  }
};

QTEST_MAIN(SyncControllerTest)
#include "test_sync_controller.moc"
