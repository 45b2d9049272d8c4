// Timeline lanes and the plot panel without a sequence: next/previous item over instants and
// span ends, lanes of several rows, the loop shading, plots sharing the time axis, and the
// lane builder's placement of video and IMU frames by their clock models.
#include <QSignalSpy>
#include <QTest>

#include "app/window/timeline_lanes.h"
#include "widgets/panels/plot_panel.h"
#include "widgets/timeline/timeline_widget.h"

using namespace s4d;

class TimelineLanesTest : public QObject {
  Q_OBJECT
 private slots:
  void adjacentItemsOverInstantsAndSpans() {
    ui::TimelineWidget tl;
    ui::TimelineLane a{"peaks", Qt::yellow, {1.0, 3.0, 5.0}, {}};
    ui::TimelineLane b{
        "segments", Qt::green, {}, {{2.0, 4.0, Qt::green, "s"}, {6.0, 7.5, Qt::red, "t"}}};
    b.id = "segments";
    tl.setLanes({a, b});
    tl.setExtent(0, 10);
    QCOMPARE(tl.laneIndex("segments"), 1);
    QCOMPARE(tl.laneIndex("nothing"), -1);
    QCOMPARE(*tl.adjacentItemTime(0, 1.0, +1), 3.0);
    QCOMPARE(*tl.adjacentItemTime(0, 1.5, -1), 1.0);
    QCOMPARE(*tl.adjacentItemTime(0, 3.0, -1), 1.0);
    QVERIFY(!tl.adjacentItemTime(0, 5.0, +1));
    QVERIFY(!tl.adjacentItemTime(0, 0.5, -1));
    QCOMPARE(*tl.adjacentItemTime(1, 0.0, +1), 2.0);
    QCOMPARE(*tl.adjacentItemTime(1, 2.0, +1), 4.0);
    QCOMPARE(*tl.adjacentItemTime(1, 4.5, +1), 6.0);
    QCOMPARE(*tl.adjacentItemTime(1, 6.5, -1), 6.0);
    QCOMPARE(*tl.adjacentItemTime(1, 9.0, -1), 7.5);
    QVERIFY(!tl.adjacentItemTime(5, 0.0, +1));
  }

  void multiRowLanesAreTallerAndLoopShades() {
    ui::TimelineWidget tl;
    ui::TimelineLane one{"one", Qt::blue, {}, {}};
    ui::TimelineLane tracks{"tracks", Qt::white, {}, {}};
    tracks.rows = 8;
    tl.setLanes({one, tracks, one});
    QVERIFY(tl.minimumHeight() > 20 + 3 * 22);
    QVERIFY(!tl.hasLoopRange());
    tl.setLoopRange(1, 2);
    QVERIFY(tl.hasLoopRange());
    tl.setLoopRange(0, -1);
    QVERIFY(!tl.hasLoopRange());
  }

  void plotsShareTheTimelineAxis() {
    ui::TimelineWidget tl;
    ui::PlotPanel plots;
    tl.resize(896, 120);
    plots.resize(896, 200);
    QObject::connect(&tl, &ui::TimelineWidget::visibleRangeChanged, &plots,
                     &ui::PlotPanel::setTimeRange);
    tl.setExtent(10, 30);
    QCOMPARE(plots.timeBegin(), 10.0);
    QCOMPARE(plots.timeEnd(), 30.0);
    tl.zoomBy(0.5, 20);
    QCOMPARE(plots.timeBegin(), tl.visibleBegin());
    QCOMPARE(plots.timeEnd(), tl.visibleEnd());
    // Same label width, same pixel for the same time.
    QCOMPARE(plots.xAtTime(17.0), tl.xAtTime(17.0));
    plots.addCurve("eval.mpjpe", "MPJPE (mm)", {"run 1", Qt::red, {10, 20}, {1, 2}});
    plots.addCurve("eval.mpjpe", "MPJPE (mm)", {"run 2", Qt::blue, {10, 20}, {3, 4}});
    plots.addCurve("eval.mpjpe", "MPJPE (mm)", {"run 1", Qt::red, {10, 20, 30}, {1, 2, 3}});
    QCOMPARE(plots.plots().size(), std::size_t(1));
    QCOMPARE(plots.plot("eval.mpjpe")->curves.size(), std::size_t(2));
    QCOMPARE(plots.plot("eval.mpjpe")->curves.back().times.size(), std::size_t(3));
    QSignalSpy scrub(&plots, &ui::PlotPanel::scrubbed);
    QTest::mouseClick(&plots, Qt::LeftButton, {}, QPoint(int(plots.xAtTime(18.0)), 50));
    QCOMPARE(scrub.count(), 1);
    QVERIFY(std::abs(scrub[0][0].toDouble() - 18.0) < 0.05);
    plots.grab();  // paints every plot without crashing (NaN gaps included)
    plots.addCurve("eval.mpjpe", "MPJPE (mm)", {"gaps", Qt::green, {10, 15, 20}, {1, NAN, 2}});
    plots.grab();
  }

  // A LiDAR frame without a PCD file is a gap: no tick on the LiDAR lane, a mark at its time
  // on the gaps lane, and the frames after it keep their times.
  void lidarGapsGetTheirOwnLane() {
    app::LaneInputs in;
    in.lidarTimes = {100.0, 100.05, 100.1, 100.15, 100.2};
    in.lidarGaps = {1, 3};
    const auto lanes = app::buildTimelineLanes(in);
    QCOMPARE(lanes[0].id, QString("lidar"));
    QCOMPARE(lanes[0].instants, (std::vector<double>{100.0, 100.1, 100.2}));
    QCOMPARE(lanes[1].id, QString("lidar.gaps"));
    QCOMPARE(lanes[1].instants, (std::vector<double>{100.05, 100.15}));
    in.lidarGaps.clear();
    const auto complete = app::buildTimelineLanes(in);
    QCOMPARE(complete[0].instants.size(), std::size_t(5));
    QVERIFY(complete[1].id != QString("lidar.gaps"));
  }

  void laneBuilderPlacesStreamsByTheirClocks() {
    app::LaneInputs in;
    in.lidarTimes = {100.0, 100.05, 100.1};
    in.videoStreamTimes = {0.0, 1 / 30.0, 2 / 30.0};
    in.imuFrames = 5;
    in.imuRate = 100;
    in.clocks.video.model = pipeline::constantClock(100.2, 1e-3);
    in.clocks.imu.model = pipeline::constantClock(99.0);
    std::vector<std::vector<Detection>> boxes(3);
    for (int f = 0; f < 3; ++f) {
      boxes[f].push_back(Detection{f, 7, {}, 1.0});
      if (f == 2) boxes[f].push_back(Detection{f, 9, {}, 1.0});
    }
    in.boxesByVideoFrame = &boxes;
    in.performerTrack = 7;
    in.bookmarks = {100.05};
    const auto lanes = app::buildTimelineLanes(in);
    QStringList ids;
    for (const auto& l : lanes) ids << l.id;
    QCOMPARE(ids, (QStringList{"lidar", "video", "imu", "tracks", "bookmarks"}));
    QCOMPARE(lanes[1].instants.size(), std::size_t(3));
    QCOMPARE(lanes[1].instants[2], 1.001 * (2 / 30.0) + 100.2);
    QCOMPARE(lanes[2].instants[4], 99.04);
    const auto& tracks = lanes[3];
    QCOMPARE(tracks.rows, 2);
    QCOMPARE(tracks.spans.size(), std::size_t(2));
    QCOMPARE(tracks.spans[0].label, QString("#7"));  // the performer on top
    QVERIFY(tracks.spans[0].highlighted);
    QCOMPARE(tracks.spans[0].begin, 100.2);
    QCOMPARE(tracks.spans[1].row, 1);
  }

  // A frame drop: the video lost 0.3 s after stream time 2 s and the IMU 0.05 s after 0.5 s;
  // every tick after a drop is placed by the later segment, not by the first one.
  void lanesFollowEverySegmentOfAPiecewiseClock() {
    app::LaneInputs in;
    in.lidarTimes = {100.0, 101.0};
    for (int f = 0; f < 120; ++f) in.videoStreamTimes.push_back(f / 30.0);
    in.imuFrames = 100;
    in.imuRate = 100;
    in.clocks.video.model = pipeline::constantClock(100.2);
    in.clocks.video.model.segments.push_back({2.0, {100.5, 0.0}});
    in.clocks.imu.model = pipeline::constantClock(99.0);
    in.clocks.imu.model.segments.push_back({0.5, {99.05, 0.0}});
    std::vector<std::vector<Detection>> boxes(120);
    for (int f = 0; f < 120; ++f) boxes[f].push_back(Detection{f, 3, {}, 1.0});
    in.boxesByVideoFrame = &boxes;
    const auto lanes = app::buildTimelineLanes(in);
    QCOMPARE(lanes[1].id, QString("video"));
    QCOMPARE(lanes[1].instants[59], 59 / 30.0 + 100.2);  // before the drop
    QCOMPARE(lanes[1].instants[60], 60 / 30.0 + 100.5);  // the first frame after it
    QCOMPARE(lanes[1].instants[119], 119 / 30.0 + 100.5);
    QCOMPARE(lanes[2].id, QString("imu"));
    QCOMPARE(lanes[2].instants[49], 0.49 + 99.0);
    QCOMPARE(lanes[2].instants[50], 0.5 + 99.05);
    QCOMPARE(lanes[3].id, QString("tracks"));
    QVERIFY(std::abs(lanes[3].spans.back().end - (119 / 30.0 + 100.5 + 1 / 30.0)) < 1e-9);
    // The inverse (the video pane's frame for a master time) goes through the segments too.
    const auto& v = in.clocks.video.model;
    QVERIFY(std::abs(v.toStream(101.0) - 0.8) < 1e-9);
    QVERIFY(std::abs(v.toStream(103.0) - 2.5) < 1e-9);
    // Master times inside the lost 0.3 s map before the drop (the last frame recorded).
    QVERIFY(v.toStream(102.35) < 2.0);
  }
};

QTEST_MAIN(TimelineLanesTest)
#include "test_timeline_lanes.moc"
