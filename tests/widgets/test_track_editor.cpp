// The track editor offscreen on a generated sequence: Ctrl+T tracks the detections into the
// project, a track is picked in the video pane and in the Tracks dock, Alt+M splits it at
// the playhead, M merges the picked pair, Ctrl+Z undoes, P marks the performer; after each
// step the project's track.box items, the dock and the timeline's tracks lane agree. Boxes by
// hand: a mouse drag on the picked track's box edge in the video pane stores one undoable
// hand box (undo restores the stored JSON), Shift+drag draws one, Alt+B then a drag on a
// frame without a box adds a new track; the overlays draw the project's boxes only.
// Ctrl+Shift+R reassigns one frame.
#include <QAction>
#include <QApplication>
#include <QSignalSpy>
#include <QTest>
#include <optional>
#include <string>

#include "app/project/project_session.h"
#include "app/window/action_registry.h"
#include "app/window/main_window.h"
#include "app/window/review_panes_controller.h"
#include "app/window/sequence_view_controller.h"
#include "app/window/track_edit_controller.h"
#include "core/overlay/overlay_primitives.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"
#include "core/project/undo_stack.h"
#include "core/synth/generator.h"
#include "core/synth/synth_options.h"
#include "core/track/project_tracks.h"
#include "core/track/track_set.h"
#include "test_support.h"
#include "widgets/panels/track_panel.h"
#include "widgets/timeline/playback_controller.h"
#include "widgets/timeline/timeline_widget.h"
#include "widgets/video/video_pane.h"

using namespace s4d;

class TrackEditorTest : public QObject {
  Q_OBJECT
  std::unique_ptr<test::TempDir> dir_;
  QString seq_;
  std::unique_ptr<app::MainWindow> w_;
  app::TrackEditController* tracks_ = nullptr;

  ProjectStore& store() { return w_->project()->store(); }
  int boxesOf(int id) {
    return static_cast<int>(store().trackItems(annotation_kinds::kTrackBox, id).size());
  }
  // A registered action with a shortcut, triggered as its key would (offscreen windows are
  // not always active, so the key itself may not reach a window shortcut).
  void press(const char* actionId) {
    QAction* a = w_->actions()->action(actionId);
    QVERIFY2(a, actionId);
    QVERIFY2(!a->shortcut().isEmpty(), actionId);
    a->trigger();
  }
  // The playhead on the LiDAR frame showing video frame >= `videoFrame`; waits until the
  // pane shows that frame with its overlay. Returns the video frame shown.
  int showVideoFrame(int videoFrame) {
    const auto* pb = w_->playback();
    int lidar = 0;
    for (int f = 0; f < pb->frameCount(); ++f)
      if (w_->sequenceView()->videoFrameForTime(pb->frameTimes()[std::size_t(f)]) >= videoFrame) {
        lidar = f;
        break;
      }
    w_->playback()->setCurrentFrame(lidar);
    const int shown = tracks_->playheadVideoFrame();
    [&] {
      QTRY_VERIFY_WITH_TIMEOUT(w_->videoPane()->frameIndex() == shown, 10000);
      w_->reviewPanes()->waitForOverlayIdle();
      QTRY_VERIFY_WITH_TIMEOUT(w_->videoPane()->overlayShown(), 10000);
    }();
    return shown;
  }
  std::optional<Box2d> projectBox(int id, int frame) {
    for (const Detection& d : tracks_->tracks().boxes)
      if (d.trackId == id && d.frame == frame) return d.box;
    return std::nullopt;
  }
  std::optional<std::string> storedBox(int id, int frame) {
    for (const auto& item : store().trackItems(annotation_kinds::kTrackBox, id))
      if (item.frame == frame) return item.value;
    return std::nullopt;
  }
  QPoint widgetAt(double u, double v) { return w_->videoPane()->widgetPointAt({u, v}).toPoint(); }
  void drag(QPoint from, QPoint to, Qt::KeyboardModifiers mods = Qt::NoModifier) {
    ui::VideoPane* pane = w_->videoPane();
    QTest::mousePress(pane, Qt::LeftButton, mods, from);
    QTest::mouseMove(pane, (from + to) / 2);
    QTest::mouseMove(pane, to);
    QTest::mouseRelease(pane, Qt::LeftButton, mods, to);
  }

 private slots:
  void initTestCase() {
    dir_ = std::make_unique<test::TempDir>("trackeditor");
    synth::SynthOptions o = synth::lightSynthOptions(6.0);
    o.lidarBeams = 16;
    o.lidarColumns = 256;
    NullJobContext job;
    seq_ = QString::fromStdString(
        synth::generateCapture(o, dir_->path() / "seq", job).sequenceDir.string());
    w_ = std::make_unique<app::MainWindow>();
    w_->setProjectFileOverride(QString::fromStdString((dir_->path() / "t.s4dproj").string()));
    w_->show();
    QSignalSpy extras(w_->reviewPanes(), &app::ReviewPanesController::extrasLoaded);
    w_->openSequence(seq_);
    QVERIFY(extras.wait(60000));
    QVERIFY(w_->project());
    tracks_ = w_->findChild<app::TrackEditController*>("trackEditController");
    QVERIFY(tracks_);
  }
  void cleanupTestCase() { w_.reset(); }

  void shortcutsAreRegisteredWithoutConflicts() {
    for (const char* id : {"tracks.merge", "tracks.split", "tracks.acceptJoin", "tracks.performer",
                           "tracks.nextEnd", "tracks.prevEnd", "tracks.import", "tracks.reassign",
                           "tracks.delete", "tracks.interpolate"}) {
      QAction* a = w_->actions()->action(id);
      QVERIFY2(a && !a->shortcut().isEmpty(), id);
      QCOMPARE(w_->actions()->actionForShortcut(a->shortcut()), a);
    }
    QCOMPARE(w_->actions()->action("tracks.merge")->shortcut(), QKeySequence("M"));
    QCOMPARE(w_->actions()->action("tracks.split")->shortcut(), QKeySequence("Alt+M"));
  }

  void importPickSplitMergeUndoPerformer() {
    // Ctrl+T: the tracker runs as a job, the import is one undoable step.
    QSignalSpy changed(tracks_, &app::TrackEditController::tracksChanged);
    const std::size_t steps = w_->project()->undoStack().count();
    press("tracks.import");
    QTRY_VERIFY_WITH_TIMEOUT(!tracks_->tracks().boxes.empty(), 30000);
    QCOMPARE(w_->project()->undoStack().count(), steps + 1);
    const auto spans = track::trackSpans(tracks_->tracks().boxes);
    QVERIFY(!spans.empty());
    QCOMPARE(tracks_->panel()->trackCount(), static_cast<int>(spans.size()));
    // The timeline's tracks lane shows the project's tracks.
    const int laneIndex = w_->timeline()->laneIndex("tracks");
    QVERIFY(laneIndex >= 0);

    // Pick the longest track by clicking its box in the video pane, at mid-track.
    track::TrackSpan longest = spans[0];
    for (const auto& s : spans)
      if (s.boxCount > longest.boxCount) longest = s;
    const int T = longest.id;
    const auto* pb = w_->playback();
    int lidar = 0;
    for (int f = 0; f < pb->frameCount(); ++f) {
      const int v = w_->sequenceView()->videoFrameForTime(pb->frameTimes()[std::size_t(f)]);
      if (v >= (longest.firstFrame + longest.lastFrame) / 2) {
        lidar = f;
        break;
      }
    }
    w_->playback()->setCurrentFrame(lidar);
    const int videoFrame = tracks_->playheadVideoFrame();
    w_->reviewPanes()->waitForOverlayIdle();
    QTRY_VERIFY_WITH_TIMEOUT(w_->reviewPanes()->overlayVideoFrame() == videoFrame, 10000);
    const Detection* box = nullptr;
    for (const Detection& d : tracks_->tracks().boxes)
      if (d.trackId == T && d.frame == videoFrame) box = &d;
    QVERIFY2(box, "the longest track has a box at the playhead");
    const double u = (box->box.x1 + box->box.x2) / 2, v = (box->box.y1 + box->box.y2) / 2;
    emit w_->videoPane()->pixelPicked(u, v);
    QVERIFY(tracks_->selectedTrack() >= 0);
    tracks_->pickTrack(T);  // a smaller box in front may have won the click
    QCOMPARE(tracks_->panel()->selectedTrack(), T);

    // Alt+M: split at the playhead into a new track.
    const int before = boxesOf(T);
    press("tracks.split");
    const int N = track::nextFreeTrackId(tracks_->tracks().boxes) - 1;
    QVERIFY(N != T);
    QCOMPARE(boxesOf(T) + boxesOf(N), before);
    QCOMPARE(static_cast<int>(store().trackItems(annotation_kinds::kTrackBox, N).front().frame),
             videoFrame);
    QCOMPARE(tracks_->panel()->trackCount(), static_cast<int>(spans.size()) + 1);

    // Pick the new part, then the old: M merges the first pick into the second.
    tracks_->pickTrack(N);
    tracks_->pickTrack(T);
    QCOMPARE(tracks_->firstPick(), N);
    press("tracks.merge");
    QCOMPARE(boxesOf(T), before);
    QCOMPARE(boxesOf(N), 0);

    // Ctrl+Z undoes the merge: the split is back.
    QCOMPARE(w_->actions()->action("edit.undo")->shortcut(), QKeySequence(QKeySequence::Undo));
    w_->actions()->action("edit.undo")->trigger();
    QCOMPARE(boxesOf(N), before - boxesOf(T));
    QVERIFY(boxesOf(N) > 0);

    // P marks the selected track as the performer; the dock shows it.
    tracks_->pickTrack(T);
    press("tracks.performer");
    const auto performer = store().get(annotation_kinds::kPerformerTrack, "performer");
    QVERIFY(performer);
    QCOMPARE(QString::fromStdString(*performer), QString("{\"track\":%1}").arg(T));
    QVERIFY(tracks_->tracks().performer == T);
    const auto& lane = w_->timeline()->lanes()[std::size_t(w_->timeline()->laneIndex("tracks"))];
    bool highlighted = false;
    for (const auto& s : lane.spans)
      highlighted |= s.highlighted && s.label == QString("#%1").arg(T);
    QVERIFY(highlighted);

    // A click on a bar of the timeline's tracks lane picks that track.
    tracks_->pickTrack(N);
    const int li = w_->timeline()->laneIndex("tracks");
    const auto& bars = w_->timeline()->lanes()[std::size_t(li)].spans;
    int bar = -1;
    for (std::size_t i = 0; i < bars.size(); ++i)
      if (bars[i].label == QString("#%1").arg(T)) bar = static_cast<int>(i);
    QVERIFY(bar >= 0);
    emit w_->timeline()->spanClicked(li, bar);
    QCOMPARE(tracks_->selectedTrack(), T);

    // A refused edit says why and changes nothing.
    const std::size_t count = w_->project()->undoStack().count();
    tracks_->pickTrack(T);
    QVERIFY(!tracks_->setPerformerToSelected());  // already the performer
    QVERIFY(tracks_->panel()->status().startsWith("Refused"));
    QCOMPARE(w_->project()->undoStack().count(), count);
    QVERIFY(changed.count() > 0);
  }

  void handBoxesWithTheMouseAreUndoableAndTheOverlayDrawsTheProjectsBoxes() {
    const auto spans = track::trackSpans(tracks_->tracks().boxes);
    track::TrackSpan longest = spans[0];
    for (const auto& s : spans)
      if (s.boxCount > longest.boxCount) longest = s;
    const int T = longest.id;
    const int frame = showVideoFrame(longest.firstFrame + 3);
    auto before = projectBox(T, frame);
    QVERIFY2(before, "the longest track has a box on the frame shown");
    const auto beforeJson = storedBox(T, frame);
    tracks_->pickTrack(T);
    ui::VideoPane* pane = w_->videoPane();
    QVERIFY(pane->boxEditingEnabled());
    QCOMPARE(pane->editableTrack(), T);
    const double s = pane->imageView().scale();
    QVERIFY(s > 0);

    // Drag the right edge 30 widget pixels right: one undoable hand box.
    const std::size_t steps = w_->project()->undoStack().index();
    const Box2d b = *before;
    const QPoint edge = widgetAt(b.x2, (b.y1 + b.y2) / 2);
    drag(edge, edge + QPoint(30, 0));
    QCOMPARE(w_->project()->undoStack().index(), steps + 1);
    const auto after = projectBox(T, frame);
    QVERIFY(after);
    QCOMPARE(after->x1, b.x1);
    QCOMPARE(after->y1, b.y1);
    QCOMPARE(after->y2, b.y2);
    QVERIFY2(std::abs(after->x2 - (b.x2 + 30 / s)) < 1.0 / s,
             qPrintable(QString("%1 vs %2").arg(after->x2).arg(b.x2 + 30 / s)));
    QVERIFY(storedBox(T, frame)->find("\"manual\"") != std::string::npos);
    // The overlay worker draws the project's boxes only: the edited one, no file boxes.
    w_->reviewPanes()->waitForOverlayIdle();
    QTRY_VERIFY_WITH_TIMEOUT(
        pane->overlay() && pane->overlay()->videoFrame == frame &&
            [&] {
              for (const auto& o : pane->overlay()->boxes)
                if (o.trackId == T) return o.box.x2 == after->x2;
              return false;
            }(),
        10000);
    std::size_t projectBoxes = 0;
    for (const Detection& d : tracks_->tracks().boxes) projectBoxes += d.frame == frame;
    QCOMPARE(pane->overlay()->boxes.size(), projectBoxes);
    for (const auto& o : pane->overlay()->boxes) {
      const auto p = projectBox(o.trackId, frame);
      QVERIFY(p);
      QCOMPARE(o.box.x1, p->x1);
      QCOMPARE(o.box.y2, p->y2);
    }

    // Ctrl+Z: the stored box is exactly what it was.
    w_->actions()->action("edit.undo")->trigger();
    QCOMPARE(storedBox(T, frame), beforeJson);
    QCOMPARE(projectBox(T, frame)->x2, b.x2);

    // Move it by dragging inside, then Shift+drag draws a new box for T on this frame.
    const QPoint inside = widgetAt((b.x1 + b.x2) / 2, (b.y1 + b.y2) / 2);
    drag(inside, inside + QPoint(-20, 10));
    QVERIFY(std::abs(projectBox(T, frame)->x1 - (b.x1 - 20 / s)) < 1.0 / s);
    QVERIFY(std::abs(projectBox(T, frame)->y2 - (b.y2 + 10 / s)) < 1.0 / s);
    const QPoint a = widgetAt(10, 10), c = widgetAt(60, 110);
    drag(a, c, Qt::ShiftModifier);
    const Box2d drawn = *projectBox(T, frame);
    QVERIFY(std::abs(drawn.x1 - 10) < 1 && std::abs(drawn.y2 - 110) < 1);
    QCOMPARE(w_->project()->undoStack().index(), steps + 2);
    w_->actions()->action("edit.undo")->trigger();
    w_->actions()->action("edit.undo")->trigger();
    QCOMPARE(storedBox(T, frame), beforeJson);

    // Alt+B, then a plain drag: a box for the selected track (no new track).
    const int fresh = track::nextFreeTrackId(tracks_->tracks().boxes);
    press("tracks.drawBox");
    QVERIFY(pane->drawMode());
    drag(widgetAt(20, 30), widgetAt(80, 130));
    QVERIFY(!pane->drawMode());
    QVERIFY(projectBox(T, frame));  // drawn for the selected track T here
    QVERIFY(std::abs(projectBox(T, frame)->x1 - 20) < 1);
    w_->actions()->action("edit.undo")->trigger();
    QCOMPARE(storedBox(T, frame), beforeJson);
    QCOMPARE(track::nextFreeTrackId(tracks_->tracks().boxes), fresh);

    // Escape during a drag stores nothing.
    const std::size_t count = w_->project()->undoStack().index();
    QTest::mousePress(pane, Qt::LeftButton, Qt::NoModifier, edge);
    QTest::mouseMove(pane, edge + QPoint(40, 0));
    QVERIFY(pane->boxDrag().moved());
    QTest::keyClick(pane, Qt::Key_Escape);
    QTest::mouseRelease(pane, Qt::LeftButton, Qt::NoModifier, edge + QPoint(40, 0));
    QCOMPARE(w_->project()->undoStack().index(), count);
    QCOMPARE(storedBox(T, frame), beforeJson);
  }

  void reassignOneFrameAndANewTrackByHand() {
    QAction* a = w_->actions()->action("tracks.reassignFrame");
    QVERIFY(a);
    QCOMPARE(a->shortcut(), QKeySequence("Ctrl+Shift+R"));
    QCOMPARE(w_->actions()->actionForShortcut(a->shortcut()), a);
    QCOMPARE(w_->actions()->action("tracks.drawBox")->shortcut(), QKeySequence("Alt+B"));
    const auto spans = track::trackSpans(tracks_->tracks().boxes);
    track::TrackSpan longest = spans[0];
    for (const auto& s : spans)
      if (s.boxCount > longest.boxCount) longest = s;
    const int T = longest.id;
    const int frame = showVideoFrame(longest.firstFrame + 5);
    QVERIFY(projectBox(T, frame));
    const int fresh = track::nextFreeTrackId(tracks_->tracks().boxes);
    // A new track by hand (what a box drawn with no track selected does), on the frame
    // before: it is picked.
    QVERIFY(tracks_->setBoxByHand(-1, frame - 1, Box2d{5, 5, 40, 90}));
    QVERIFY(projectBox(fresh, frame - 1));
    QCOMPARE(tracks_->selectedTrack(), fresh);
    // Ctrl+Shift+R: T's box on the playhead frame alone gets the new track's ID.
    const int boxesOfT = boxesOf(T);
    tracks_->pickTrack(T);
    tracks_->pickTrack(fresh);
    QCOMPARE(tracks_->firstPick(), T);
    QCOMPARE(tracks_->playheadVideoFrame(), frame);
    press("tracks.reassignFrame");
    QVERIFY(!projectBox(T, frame));
    QVERIFY(projectBox(fresh, frame));
    QCOMPARE(boxesOf(T), boxesOfT - 1);
    w_->actions()->action("edit.undo")->trigger();
    w_->actions()->action("edit.undo")->trigger();
    QCOMPARE(boxesOf(T), boxesOfT);
    QCOMPARE(boxesOf(fresh), 0);
  }
};

QTEST_MAIN(TrackEditorTest)
#include "test_track_editor.moc"
