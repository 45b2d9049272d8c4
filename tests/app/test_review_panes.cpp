// The review panes offscreen on a generated sequence: lanes placed by the clock models
// (dataset_params default, then the project's sync.clock), tracks/peaks/segments lanes,
// next/previous item, loop range, draggable peaks, and the video pane, overlays and plots
// following the playhead; a scripted scrub measures the longest event-loop stall.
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
#include "app/window/sequence_view_controller.h"
#include "core/labels/dataset_params.h"
#include "core/project/project_store.h"
#include "core/sequence/sequence.h"
#include "core/synth/generator.h"
#include "core/synth/synth_options.h"
#include "test_support.h"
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
    last = clock.nsecsElapsed();
    beat.start(2);
    scrub.start(16);
    QTest::qWait(4000);
    scrub.stop();
    beat.stop();
    qInfo("scrubbed %d times in 4 s; longest event-loop stall %.1f ms", moves, longest / 1e6);
    QVERIFY(moves > 50);
  }
};

QTEST_MAIN(ReviewPanesTest)
#include "test_review_panes.moc"
