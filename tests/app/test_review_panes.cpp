// The review panes offscreen on a generated sequence: lanes placed by the clock models
// (dataset_params default, then the project's sync.clock), tracks/peaks/segments lanes,
// next/previous item, loop range, draggable peaks, and the video pane, overlays and plots
// following the playhead; a piecewise (frame-drop) clock places the video frame and the lane
// ticks after the drop by its later segment; the 3D frustum takes the project's calibration
// when it changes; a scripted scrub measures the longest event-loop stall.
#include <QAction>
#include <QApplication>
#include <QElapsedTimer>
#include <QMouseEvent>
#include <QSignalSpy>
#include <QTest>
#include <QTimer>
#include <random>

#include "app/project/project_session.h"
#include "app/window/action_registry.h"
#include "app/window/main_window.h"
#include "app/window/review_panes_controller.h"
#include "app/window/scene_layers_controller.h"
#include "app/window/sequence_view_controller.h"
#include "app/window/video_follow.h"
#include "core/labels/dataset_params.h"
#include "core/project/annotation_commands.h"
#include "core/project/macro_command.h"
#include "core/project/project_store.h"
#include "core/sequence/sequence.h"
#include "core/synth/generator.h"
#include "core/synth/synth_options.h"
#include "test_support.h"
#include "widgets/layers/camera_frustum_layer.h"
#include "widgets/panels/plot_panel.h"
#include "widgets/timeline/playback_controller.h"
#include "widgets/timeline/timeline_widget.h"
#include "widgets/video/video_pane.h"

using namespace s4d;

namespace {
const ui::TimelineLane* lane(const ui::TimelineWidget* tl, const char* id) {
  const int i = tl->laneIndex(id);
  return i < 0 ? nullptr : &tl->lanes()[static_cast<std::size_t>(i)];
}
}  // namespace

class ReviewPanesTest : public QObject {
  Q_OBJECT
  std::unique_ptr<test::TempDir> dir_;
  QString seq_;
  std::unique_ptr<app::MainWindow> w_;

  void openFresh(const char* projectName) {
    w_ = std::make_unique<app::MainWindow>();
    w_->setProjectFileOverride(QString::fromStdString((dir_->path() / projectName).string()));
    w_->show();
    QSignalSpy extras(w_->reviewPanes(), &app::ReviewPanesController::extrasLoaded);
    w_->openSequence(seq_);
    QVERIFY(extras.wait(60000));
    QVERIFY(w_->project());
  }

 private slots:
  void initTestCase() {
    dir_ = std::make_unique<test::TempDir>("reviewpanes");
    synth::SynthOptions o = synth::lightSynthOptions(6.0);
    o.lidarBeams = 16;
    o.lidarColumns = 256;
    NullJobContext job;
    seq_ = QString::fromStdString(
        synth::generateCapture(o, dir_->path() / "seq", job).sequenceDir.string());
  }
  void cleanup() { w_.reset(); }

  void lanesArePlacedByTheClockModels() {
    openFresh("lanes.s4dproj");
    const Sequence* seq = w_->sequenceView()->sequence();
    const auto params = labels::readDatasetParams(seq->layout().datasetParams);
    // Default: the public tools' rule, offset = first lidar key - first rgb key.
    const double videoOffset = params.lidarSync.front() - params.rgbSync.front();
    const auto* tl = w_->timeline();
    const auto* video = lane(tl, "video");
    QVERIFY(video);
    QVERIFY(video->instants.size() > 100);
    QVERIFY(std::abs(video->instants[0] - videoOffset) < 1e-6);
    QCOMPARE(w_->sequenceView()->streamClocks().video.source, std::string("dataset_params"));
    const auto* imu = lane(tl, "imu");
    QVERIFY(imu);
    std::size_t imuFrames = 0;
    for (const auto& s : seq->summaries())
      if (s.name == "imu_npz") imuFrames = s.count;
    QCOMPARE(imu->instants.size(), imuFrames);
    const double imuOffset = params.lidarSync.front() - params.mocapSync.front();
    QVERIFY(std::abs(imu->instants[0] - imuOffset) < 1e-6);
    QVERIFY(std::abs(imu->instants[10] - imu->instants[0] - 10 / *params.mocapFramerate) < 1e-6);
    const auto* tracks = lane(tl, "tracks");
    QVERIFY(tracks && !tracks->spans.empty());
    int highlighted = 0;
    for (const auto& s : tracks->spans) highlighted += s.highlighted;
    QVERIFY(highlighted >= 1);  // the performer's bar
    QCOMPARE(tl->lanes().back().id, QString("bookmarks"));

    // The project's clock replaces the default: the video pane follows it.
    auto& store = w_->project()->store();
    store.put("sync.clock", "video",
              R"({"offset": 1634710215.1, "scale": 1.0, "reference": "lidar"})");
    w_->reviewPanes()->setProject(w_->project());
    QCOMPARE(w_->sequenceView()->streamClocks().video.source, std::string("project"));
    QVERIFY(std::abs(lane(tl, "video")->instants[0] - 1634710215.1) < 1e-6);
    const double t = seq->lidarTimes()[40];
    w_->playback()->setCurrentFrame(40);
    const int want = static_cast<int>(std::lround((t - 1634710215.1) * params.rgbInfo->camera.fps));
    QVERIFY(std::abs(w_->sequenceView()->videoFrameForCurrentTime() - want) <= 1);
    QTRY_COMPARE_WITH_TIMEOUT(w_->videoPane()->frameIndex(),
                              w_->sequenceView()->videoFrameForCurrentTime(), 10000);
  }

  void projectLanesNavigationLoopAndDrag() {
    openFresh("items.s4dproj");
    const Sequence* seq = w_->sequenceView()->sequence();
    const auto& times = seq->lidarTimes();
    auto& store = w_->project()->store();
    store.put("fit.segment", "s1", R"({"first": 20, "last": 40, "label": "walk"})");
    store.put("fit.result", "s1", R"({"state": "accepted", "metrics": {}})");
    store.put("fit.segment", "s2", R"({"first": 60, "last": 70, "label": "jump"})");
    store.put("sync.peak", "lidar/0",
              QString(R"({"time": %1, "source": "auto"})").arg(times[30], 0, 'f', 6).toStdString());
    store.put("review.item", "r1", R"({"frame": 50, "problem": "foot skate", "state": "open"})");
    w_->reviewPanes()->setProject(w_->project());
    auto* tl = w_->timeline();
    const auto* seg = lane(tl, "segments");
    QVERIFY(seg);
    QCOMPARE(seg->spans.size(), std::size_t(2));
    QCOMPARE(seg->spans[0].colour, QColor(90, 200, 110));   // accepted
    QCOMPARE(seg->spans[1].colour, QColor(120, 120, 130));  // not fitted
    QVERIFY(lane(tl, "review") && lane(tl, "review")->instants.size() == 1);

    // Next / previous item on the selected lane: segment starts and ends.
    tl->setSelectedLane(tl->laneIndex("segments"));
    w_->playback()->setCurrentFrame(0);
    auto* next = w_->actions()->action("timeline.nextItem");
    auto* prev = w_->actions()->action("timeline.prevItem");
    next->trigger();
    QCOMPARE(w_->playback()->currentFrame(), 20);
    next->trigger();
    QCOMPARE(w_->playback()->currentFrame(), 40);
    next->trigger();
    QCOMPARE(w_->playback()->currentFrame(), 60);
    prev->trigger();
    QCOMPARE(w_->playback()->currentFrame(), 40);
    tl->setSelectedLane(tl->laneIndex("review"));
    next->trigger();
    QCOMPARE(w_->playback()->currentFrame(), 50);

    // Loop range from the keyboard actions.
    w_->playback()->setCurrentFrame(5);
    w_->actions()->action("play.loopIn")->trigger();
    w_->playback()->setCurrentFrame(15);
    w_->actions()->action("play.loopOut")->trigger();
    QVERIFY(w_->playback()->hasLoop());
    QVERIFY(tl->hasLoopRange());
    w_->actions()->action("play.loopClear")->trigger();
    QVERIFY(!w_->playback()->hasLoop());

    // Dragging the LiDAR peak emits its new time (persisting is the sync GUI's job).
    tl->resize(1000, tl->minimumHeight());
    tl->showAll();
    const int peakLane = tl->laneIndex("peaks.lidar");
    QVERIFY(peakLane >= 0);
    QSignalSpy dragged(tl, &ui::TimelineWidget::instantDragged);
    double y = 21;  // the ruler is 20 px; find the lane's row by probing
    while (y < tl->height()) {
      QTest::mousePress(tl, Qt::LeftButton, {}, QPoint(5, int(y)));
      QTest::mouseRelease(tl, Qt::LeftButton, {}, QPoint(5, int(y)));
      if (tl->selectedLane() == peakLane) break;
      y += 4;
    }
    QCOMPARE(tl->selectedLane(), peakLane);
    const int x0 = int(std::lround(tl->xAtTime(times[30])));
    QTest::mousePress(tl, Qt::LeftButton, {}, QPoint(x0, int(y)));
    QMouseEvent move(QEvent::MouseMove, QPointF(x0 + 60, y), tl->mapToGlobal(QPointF(x0 + 60, y)),
                     Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(tl, &move);
    QTest::mouseRelease(tl, Qt::LeftButton, {}, QPoint(x0 + 60, int(y)));
    QCOMPARE(dragged.count(), 1);
    QCOMPARE(dragged[0][0].toString(), QString("peaks.lidar"));
    QCOMPARE(dragged[0][1].toInt(), 0);
    QVERIFY(std::abs(dragged[0][2].toDouble() - tl->timeAtX(x0 + 60)) < 1e-6);
  }

  void panesAndOverlaysFollowTheTimeline() {
    openFresh("follow.s4dproj");
    auto* panes = w_->reviewPanes();
    w_->actions()->action("overlay.lidar")->setChecked(true);
    w_->actions()->action("overlay.mesh")->setChecked(true);
    QVERIFY(panes->layers().lidarPoints && panes->layers().mesh);
    auto* tl = w_->timeline();
    tl->resize(1000, tl->minimumHeight());
    tl->showAll();
    for (int frame : {25, 60, 90}) {
      const double t = w_->playback()->frameTimes()[static_cast<std::size_t>(frame)];
      QTest::mouseClick(tl, Qt::LeftButton, {}, QPoint(int(std::lround(tl->xAtTime(t))), 25));
      QCOMPARE(w_->playback()->currentFrame(), frame);
      const int video = w_->sequenceView()->videoFrameForCurrentTime();
      QTRY_COMPARE_WITH_TIMEOUT(w_->videoPane()->frameIndex(), video, 10000);
      QTRY_COMPARE_WITH_TIMEOUT(panes->overlayVideoFrame(), video, 10000);
      QCOMPARE(panes->overlayLidarFrame(), frame);
      QVERIFY(w_->videoPane()->overlayShown());
      QVERIFY(!w_->videoPane()->overlay()->boxes.empty());
      QVERIFY(!w_->videoPane()->overlay()->lidarPoints.empty());
      QCOMPARE(panes->plotPanel()->playheadTime(), t);
    }
    const auto* feet = panes->plotPanel()->plot("imu.feet");
    QVERIFY(feet && feet->curves.size() == 2 && !feet->curves[0].times.empty());
    const auto* points = panes->plotPanel()->plot("performer.points");
    QVERIFY(points && !points->curves.empty());
    // The plots share the timeline's visible range.
    tl->zoomBy(0.5, tl->playheadTime());
    QCOMPARE(panes->plotPanel()->timeBegin(), tl->visibleBegin());
    QCOMPARE(panes->plotPanel()->timeEnd(), tl->visibleEnd());
    // Turning every overlay off leaves an empty overlay for the current frame.
    for (const char* id : {"overlay.boxes", "overlay.skeletons", "overlay.lidar", "overlay.mesh"})
      w_->actions()->action(id)->setChecked(false);
    panes->waitForOverlayIdle();
    QTRY_VERIFY_WITH_TIMEOUT(w_->videoPane()->overlay() &&
                                 w_->videoPane()->overlay()->boxes.empty() &&
                                 w_->videoPane()->overlay()->lidarPoints.empty(),
                             10000);
  }

  // The video lost 0.3 s at its stream time 2 s (and the IMU 0.05 s at 1 s): after the drop
  // the video pane shows the frame the later segment gives, 9 frames from the first one's.
  void piecewiseClockPlacesFramesAfterTheDrop() {
    openFresh("drop.s4dproj");
    const Sequence* seq = w_->sequenceView()->sequence();
    const auto params = labels::readDatasetParams(seq->layout().datasetParams);
    const double fps = params.rgbInfo->camera.fps;
    const double offset = params.lidarSync.front() - params.rgbSync.front();
    const double imuOffset = params.lidarSync.front() - params.mocapSync.front();
    auto clockJson = [](double first, double start, double later) {
      return QString(R"({"offset": %1, "scale": 1.0, "reference": "lidar", "segments": [)"
                     R"({"stream_start": null, "offset": %1, "scale": 1.0},)"
                     R"({"stream_start": %2, "offset": %3, "scale": 1.0}]})")
          .arg(first, 0, 'f', 6)
          .arg(start, 0, 'f', 6)
          .arg(later, 0, 'f', 6)
          .toStdString();
    };
    // The drops start half a frame before a frame time (frame 60, IMU sample 100).
    const double start = 59.5 / fps;
    const double rate = *params.mocapFramerate;
    auto& store = w_->project()->store();
    store.put("sync.clock", "rgb", clockJson(offset, start, offset + 0.3));
    store.put("sync.clock", "mocap", clockJson(imuOffset, 99.5 / rate, imuOffset + 0.05));
    w_->reviewPanes()->setProject(w_->project());
    QCOMPARE(w_->sequenceView()->streamClocks().video.model.segments.size(), std::size_t(2));
    const auto& times = seq->lidarTimes();
    int checkedAfterDrop = 0;
    for (int frame : {10, 20, 80, 95, 110}) {
      w_->playback()->setCurrentFrame(frame);
      const double t = times[static_cast<std::size_t>(frame)];
      const double stream = t - offset < start ? t - offset : t - offset - 0.3;
      const double exact = stream * fps;
      const int want = static_cast<int>(std::lround(exact));
      const int got = w_->sequenceView()->videoFrameForCurrentTime();
      if (std::abs(exact - std::floor(exact) - 0.5) > 0.01)
        QVERIFY2(got == want, qPrintable(QString("frame %1: video %2, want %3 (first segment: %4)")
                                             .arg(frame)
                                             .arg(got)
                                             .arg(want)
                                             .arg(std::lround((t - offset) * fps))));
      checkedAfterDrop += t - offset > 2.3;
      QTRY_COMPARE_WITH_TIMEOUT(w_->videoPane()->frameIndex(), got, 10000);
      QTRY_COMPARE_WITH_TIMEOUT(w_->reviewPanes()->overlayVideoFrame(), got, 10000);
    }
    QVERIFY(checkedAfterDrop >= 2);
    // The lane ticks: video frame k at k / fps + offset before the drop, + 0.3 s after it.
    const auto* video = lane(w_->timeline(), "video");
    QVERIFY(video && video->instants.size() > 100);
    const int firstAfter = 60;
    QVERIFY(std::abs(video->instants[firstAfter - 1] - (offset + (firstAfter - 1) / fps)) < 2e-3);
    QVERIFY(std::abs(video->instants[firstAfter] - (offset + 0.3 + firstAfter / fps)) < 2e-3);
    const auto* imu = lane(w_->timeline(), "imu");
    const int imuAfter = 100;
    QVERIFY(imu && static_cast<int>(imu->instants.size()) > imuAfter);
    QVERIFY(std::abs(imu->instants[imuAfter] - (imuOffset + 0.05 + imuAfter / rate)) < 1e-6);
    QVERIFY(std::abs(imu->instants[imuAfter - 1] - (imuOffset + (imuAfter - 1) / rate)) < 1e-6);
  }

  // The frustum follows the project's calibration as soon as it is stored (undoably, through
  // the session's change notification), and goes back to the dataset's on undo.
  void frustumUsesTheProjectCalibration() {
    openFresh("calib.s4dproj");
    auto* layers = w_->sequenceView()->sceneLayers();
    QTRY_VERIFY_WITH_TIMEOUT(layers->data() != nullptr, 30000);
    const auto dataset = layers->frustumCamera();
    QVERIFY(dataset);
    const Eigen::Matrix4d datasetL2C = layers->frustumLidarToCamera();
    QVERIFY((datasetL2C - w_->reviewPanes()->overlayLidarToCamera()).norm() < 1e-12);
    Eigen::Matrix4d shifted = datasetL2C;
    shifted(0, 3) += 0.5;
    QString matrix;
    for (int i = 0; i < 16; ++i)
      matrix += QString(i ? ", %1" : "%1").arg(shifted(i / 4, i % 4), 0, 'g', 17);
    auto macro = std::make_unique<MacroCommand>("calibrate");
    macro->add(std::make_unique<SetAnnotationCommand>(
        "calib.intrinsics", "camera", R"({"fx": 777.0, "fy": 778.0, "cx": 500.0, "cy": 400.0})"));
    macro->add(std::make_unique<SetAnnotationCommand>(
        "calib.extrinsics", "lidar2cam", "{\"matrix\": [" + matrix.toStdString() + "]}"));
    w_->project()->push(std::move(macro));
    QTRY_VERIFY(layers->frustumCamera() && layers->frustumCamera()->fx == 777.0);
    QCOMPARE(layers->frustumCamera()->cy, 400.0);
    QVERIFY((layers->frustumLidarToCamera() - shifted).norm() < 1e-12);
    QCOMPARE(w_->reviewPanes()->overlayCamera()->fx, 777.0);
    // The drawn frustum follows the playhead with the new calibration.
    w_->playback()->setCurrentFrame(12);
    QCOMPARE(layers->frustum()->frame(), 12);
    w_->project()->undo();
    QTRY_VERIFY(layers->frustumCamera() && layers->frustumCamera()->fx == dataset->fx);
    QVERIFY((layers->frustumLidarToCamera() - datasetL2C).norm() < 1e-12);
  }

  // While scrubbing, a decoded frame the playhead has left is still shown (the video follows
  // the scrub), unless the playhead's own frame is already up; errors only for that frame.
  void decodedFramesFollowTheScrub() {
    QVERIFY(app::showDecodedVideoFrame(12, 12, 3, false));   // the wanted frame
    QVERIFY(app::showDecodedVideoFrame(12, 12, 12, false));  // again (e.g. re-requested)
    QVERIFY(app::showDecodedVideoFrame(12, 12, 3, true));    // its error is shown
    QVERIFY(app::showDecodedVideoFrame(8, 12, 3, false));    // stale, but newer than shown
    QVERIFY(app::showDecodedVideoFrame(8, 12, -1, false));   // stale, nothing shown yet
    QVERIFY(!app::showDecodedVideoFrame(8, 12, 12, false));  // the exact frame stays
    QVERIFY(!app::showDecodedVideoFrame(8, 12, 3, true));    // a stale error: skipped
  }

  void scrubbingStallMeasurement() {
    openFresh("stall.s4dproj");
    w_->actions()->action("overlay.lidar")->setChecked(true);
    w_->actions()->action("overlay.mesh")->setChecked(true);
    auto* tl = w_->timeline();
    tl->resize(1000, tl->minimumHeight());
    tl->showAll();
    // A 2 ms heartbeat: the longest gap between beats is the longest event-loop stall.
    QElapsedTimer clock;
    clock.start();
    qint64 last = 0, longest = 0;
    QTimer beat;
    beat.setTimerType(Qt::PreciseTimer);
    QObject::connect(&beat, &QTimer::timeout, [&] {
      const qint64 now = clock.nsecsElapsed();
      longest = std::max(longest, now - last);
      last = now;
    });
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> x(100, 990);
    QTimer scrub;
    int moves = 0;
    QObject::connect(&scrub, &QTimer::timeout, [&] {
      QTest::mouseClick(tl, Qt::LeftButton, {}, QPoint(int(x(rng)), 25));
      ++moves;
    });
    QSignalSpy videoShown(w_->sequenceView(), &app::SequenceViewController::videoFrameShown);
    last = clock.nsecsElapsed();
    beat.start(2);
    scrub.start(16);
    QTest::qWait(4000);
    scrub.stop();
    beat.stop();
    qInfo("scrubbed %d times in 4 s; longest event-loop stall %.1f ms; %d video frames shown",
          moves, longest / 1e6, static_cast<int>(videoShown.count()));
    // At rest the pane shows exactly the playhead's frame, with its overlay.
    app::SequenceViewController* view = w_->sequenceView();
    QTRY_COMPARE_WITH_TIMEOUT(w_->videoPane()->frameIndex(), view->videoFrameForCurrentTime(),
                              20000);
    QTRY_VERIFY_WITH_TIMEOUT(w_->videoPane()->overlayShown(), 20000);
    QCOMPARE(w_->videoPane()->overlay()->videoFrame, view->videoFrameForCurrentTime());
    // Only that the scrub ran: how many of the ~250 moves get through depends on the
    // machine's load (timings are never assertions here; test_frame_step_gl reports them).
    QVERIFY(moves > 5);
  }
};

QTEST_MAIN(ReviewPanesTest)
#include "test_review_panes.moc"
