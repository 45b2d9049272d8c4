// Playback controller and timeline widget, and the composite gate that composes the window
// once per step, offscreen.
#include <QHBoxLayout>
#include <QSignalSpy>
#include <QTest>

#include "widgets/common/composite_gate.h"
#include "widgets/timeline/playback_controller.h"
#include "widgets/timeline/timeline_widget.h"

using s4d::ui::PlaybackController;
using s4d::ui::TimelineWidget;

namespace {

// A pane that counts its paints.
class CountingPane : public QWidget {
 public:
  int paints = 0;

 protected:
  void paintEvent(QPaintEvent*) override { ++paints; }
};

// Counts the window's update requests that reach it (installed before the gate, so it runs
// after it and sees only what the gate lets through: one each composite).
class CompositeCounter : public QObject {
 public:
  int composites = 0;

 protected:
  bool eventFilter(QObject*, QEvent* e) override {
    if (e->type() == QEvent::UpdateRequest) ++composites;
    return false;
  }
};

}  // namespace

class PlaybackTimelineTest : public QObject {
  Q_OBJECT
 private slots:
  void stepsAndClamps() {
    PlaybackController pb;
    std::vector<double> t;
    for (int i = 0; i < 100; ++i) t.push_back(100.0 + i * 0.05);
    pb.setFrameTimes(t);
    QCOMPARE(pb.currentFrame(), 0);
    pb.step(1);
    QCOMPARE(pb.currentFrame(), 1);
    pb.step(10);
    QCOMPARE(pb.currentFrame(), 11);
    pb.step(-100);
    QCOMPARE(pb.currentFrame(), 0);
    pb.goToEnd();
    QCOMPARE(pb.currentFrame(), 99);
    pb.step(5);
    QCOMPARE(pb.currentFrame(), 99);
  }

  void seeksToNearestFrame() {
    PlaybackController pb;
    pb.setFrameTimes({0.0, 0.05, 0.10, 0.15});
    pb.seekTime(0.074);
    QCOMPARE(pb.currentFrame(), 1);
    pb.seekTime(0.076);
    QCOMPARE(pb.currentFrame(), 2);
    pb.seekTime(-3);
    QCOMPARE(pb.currentFrame(), 0);
    pb.seekTime(99);
    QCOMPARE(pb.currentFrame(), 3);
  }

  void emitsOnlyOnChange() {
    PlaybackController pb;
    pb.setFrameTimes({0.0, 0.05, 0.10});
    QSignalSpy spy(&pb, &PlaybackController::currentFrameChanged);
    pb.setCurrentFrame(0);
    QCOMPARE(spy.count(), 0);
    pb.setCurrentFrame(2);
    QCOMPARE(spy.count(), 1);
    QCOMPARE(spy.at(0).at(0).toInt(), 2);
    QCOMPARE(spy.at(0).at(1).toDouble(), 0.10);
  }

  void speedIsClamped() {
    PlaybackController pb;
    pb.setSpeed(10);
    QCOMPARE(pb.speed(), 4.0);
    pb.setSpeed(0.01);
    QCOMPARE(pb.speed(), 0.25);
  }

  void playsInRealTimeAndStopsAtTheEnd() {
    PlaybackController pb;
    std::vector<double> t;
    for (int i = 0; i < 11; ++i) t.push_back(i * 0.02);  // 0.2 s at 50 Hz
    pb.setFrameTimes(t);
    pb.setSpeed(2.0);  // 0.1 s of wall time
    QSignalSpy playing(&pb, &PlaybackController::playingChanged);
    pb.play();
    QVERIFY(pb.isPlaying());
    QTRY_VERIFY_WITH_TIMEOUT(!pb.isPlaying(), 3000);
    QCOMPARE(pb.currentFrame(), 10);
    QCOMPARE(playing.count(), 2);
  }

  void loopsOverARange() {
    PlaybackController pb;
    std::vector<double> t;
    for (int i = 0; i < 50; ++i) t.push_back(i * 0.01);
    pb.setFrameTimes(t);
    pb.setLoopRange(10, 20);
    pb.setCurrentFrame(10);
    pb.setSpeed(4.0);
    int maxSeen = 0, wraps = 0, last = 10;
    connect(&pb, &PlaybackController::currentFrameChanged, this, [&](int f, double) {
      maxSeen = std::max(maxSeen, f);
      if (f < last) ++wraps;
      last = f;
    });
    pb.play();
    QTRY_VERIFY_WITH_TIMEOUT(wraps >= 2, 3000);
    pb.pause();
    QVERIFY(maxSeen <= 20);
  }

  void timelineMapsTimeAndScrubs() {
    TimelineWidget tl;
    tl.resize(896, 120);  // 800 px of lanes after the 96 px labels
    tl.setLanes({{"LiDAR", Qt::blue, {0.0, 1.0, 2.0}, {}}});
    tl.setExtent(0.0, 8.0);
    QCOMPARE(tl.xAtTime(0.0), 96.0);
    QCOMPARE(tl.xAtTime(8.0), 896.0);
    QCOMPARE(tl.timeAtX(496.0), 4.0);
    QSignalSpy spy(&tl, &TimelineWidget::scrubbed);
    tl.show();
    QTest::mouseClick(&tl, Qt::LeftButton, {}, QPoint(196, 30));
    QCOMPARE(spy.count(), 1);
    QCOMPARE(spy.at(0).at(0).toDouble(), 1.0);
  }

  void timelineZoomsAroundAnchorAndClamps() {
    TimelineWidget tl;
    tl.resize(896, 120);
    tl.setExtent(0.0, 10.0);
    tl.zoomBy(0.5, 5.0);
    QCOMPARE(tl.visibleBegin(), 2.5);
    QCOMPARE(tl.visibleEnd(), 7.5);
    tl.panBy(100.0);
    QCOMPARE(tl.visibleEnd(), 10.0);
    QCOMPARE(tl.visibleBegin(), 5.0);
    tl.zoomBy(100.0, 5.0);
    QCOMPARE(tl.visibleBegin(), 0.0);
    QCOMPARE(tl.visibleEnd(), 10.0);
    tl.setPlayheadTime(1.0);
    QCOMPARE(tl.playheadTime(), 1.0);
  }

  // Two panes updated at different moments compose the window twice; held, once, when
  // released (both painted in it); a late piece is bounded by the deadline; a composite owed
  // at release happens even if the next step holds again at once.
  void compositeGateComposesOncePerHeldFrame() {
    QWidget window;
    auto* layout = new QHBoxLayout(&window);
    auto* a = new CountingPane;
    auto* b = new CountingPane;
    layout->addWidget(a);
    layout->addWidget(b);
    window.resize(300, 100);
    CompositeCounter counter;
    window.installEventFilter(&counter);
    auto* gate = new s4d::ui::CompositeGate(&window);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QTRY_VERIFY(a->paints > 0 && b->paints > 0);
    QTest::qWait(50);
    auto pieceAt = [](QWidget* pane) {
      pane->update();
      QTest::qWait(40);  // the event loop runs between the pieces
    };

    int composites = counter.composites, paintsA = a->paints, paintsB = b->paints;
    pieceAt(a);
    pieceAt(b);
    QCOMPARE(counter.composites - composites, 2);  // the old behaviour: one per piece

    composites = counter.composites;
    gate->hold(10000);
    pieceAt(a);
    pieceAt(b);
    QCOMPARE(counter.composites, composites);  // nothing shown while the frame is incomplete
    QCOMPARE(a->paints, paintsA + 1);
    QVERIFY(gate->deferred() > 0);
    gate->release();
    QTRY_COMPARE(counter.composites, composites + 1);
    QTest::qWait(40);
    QCOMPARE(counter.composites, composites + 1);
    QCOMPARE(a->paints, paintsA + 2);
    QCOMPARE(b->paints, paintsB + 2);

    composites = counter.composites;
    gate->hold(60);  // a piece that never arrives: the deadline composes
    pieceAt(a);
    QTRY_COMPARE(counter.composites, composites + 1);
    QVERIFY(!gate->held());

    composites = counter.composites;
    gate->hold(10000);
    pieceAt(a);
    gate->release();
    gate->hold(10000);  // the next step, before the owed composite was delivered
    QTRY_COMPARE(counter.composites, composites + 1);
    QVERIFY(gate->held());
    gate->release();

    composites = counter.composites;
    gate->setEnabled(false);  // off: holds nothing
    gate->hold(10000);
    QVERIFY(!gate->held());
    pieceAt(a);
    QCOMPARE(counter.composites, composites + 1);
  }

  // A native child window (the 3D view on xcb) is painted by update requests of its own, so
  // holding the window's composites does not hold it; added to the gate, it waits for the
  // release like the rest of the window, and paints once then.
  void compositeGateHoldsANativeChild() {
    QWidget window;
    auto* layout = new QHBoxLayout(&window);
    auto* pane = new CountingPane;
    auto* native = new CountingPane;
    native->setAttribute(Qt::WA_DontCreateNativeAncestors);
    native->setAttribute(Qt::WA_NativeWindow);
    native->setAttribute(Qt::WA_PaintOnScreen);
    layout->addWidget(pane);
    layout->addWidget(native);
    window.resize(300, 100);
    auto* gate = new s4d::ui::CompositeGate(&window);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QTRY_VERIFY(pane->paints > 0 && native->paints > 0);
    QTest::qWait(50);

    int paints = native->paints;
    gate->hold(10000);
    native->update();
    QTRY_COMPARE(native->paints, paints + 1);  // not held: the premise of addNativeChild
    gate->release();

    gate->addNativeChild(native);
    paints = native->paints;
    const int panePaints = pane->paints;
    gate->hold(10000);
    native->update();
    pane->update();
    QTest::qWait(60);
    QCOMPARE(native->paints, paints);
    QCOMPARE(pane->paints, panePaints);
    gate->release();
    QTRY_COMPARE(native->paints, paints + 1);
    QTRY_COMPARE(pane->paints, panePaints + 1);
    QTest::qWait(40);
    QCOMPARE(native->paints, paints + 1);
  }
};

QTEST_MAIN(PlaybackTimelineTest)
#include "test_playback_timeline.moc"
