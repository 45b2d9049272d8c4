// The studio's main window, offscreen with no display: open a generated sequence, step the
// timeline, check that the LiDAR layer, the video pane and the inspector follow the
// playhead, open the shortcut sheet, refuse a conflicting shortcut, fail clearly on a bad
// folder, close; a step lays out no dock again.
#include <algorithm>
#include <filesystem>

#include <QAction>
#include <QApplication>
#include <QDockWidget>
#include <QLabel>
#include <QMap>
#include <QMenuBar>
#include <QMessageBox>
#include <QSettings>
#include <QSignalSpy>
#include <QTest>

#include "app/jobs/job_runner.h"
#include "app/project/project_session.h"
#include "app/window/action_registry.h"
#include "app/window/main_window.h"
#include "app/window/review_panes_controller.h"
#include "app/window/scene_layers_controller.h"
#include "app/window/sequence_view_controller.h"
#include "core/sequence/sequence.h"
#include "core/synth/generator.h"
#include "core/synth/synth_options.h"
#include "core/video/video_reader.h"
#include "test_support.h"
#include "widgets/common/steady_label.h"
#include "widgets/layers/point_cloud_layer.h"
#include "widgets/panels/inspector_panel.h"
#include "widgets/timeline/playback_controller.h"
#include "widgets/timeline/timeline_widget.h"
#include "widgets/video/video_pane.h"
#include "widgets/viewport/viewport_widget.h"

using namespace s4d;

namespace {

// Counts the window's layout requests and the QPropertyAnimations that end (each deletes
// itself later): a QMainWindow laid out again animates every dock's geometry.
class LayoutWatch : public QObject {
 public:
  explicit LayoutWatch(QWidget* window) : window_(window) {}
  int windowLayouts = 0, animations = 0;

 protected:
  bool eventFilter(QObject* o, QEvent* e) override {
    if (e->type() == QEvent::LayoutRequest && o == window_) ++windowLayouts;
    if (e->type() == QEvent::DeferredDelete && o->inherits("QPropertyAnimation")) ++animations;
    return false;
  }

 private:
  QWidget* window_;
};

}  // namespace

class MainWindowTest : public QObject {
  Q_OBJECT
  std::unique_ptr<test::TempDir> dir_;
  QString seq_;

 private slots:
  void initTestCase() {
    dir_ = std::make_unique<test::TempDir>("mainwindow");
    synth::SynthOptions o = synth::lightSynthOptions(5.0);
    o.lidarBeams = 16;
    o.lidarColumns = 128;
    o.videoWidth = 160;
    o.videoHeight = 90;
    NullJobContext job;
    const auto summary = synth::generateCapture(o, dir_->path() / "seq", job);
    seq_ = QString::fromStdString(summary.sequenceDir.string());
    QVERIFY(summary.lidarFrames > 50);
  }

  void opensSequenceAndFollowsThePlayhead() {
    app::MainWindow w;
    w.show();
    QCOMPARE(w.viewport()->backend(), ui::ViewportWidget::Backend::Placeholder);
    QVERIFY(w.findChild<QLabel*>("viewportPlaceholder"));
    for (const char* dock : {"videoDock", "timelineDock", "inspectorDock", "logDock"})
      QVERIFY2(w.findChild<QDockWidget*>(dock), dock);

    QSignalSpy opened(&w, &app::MainWindow::sequenceOpened);
    w.openSequence(seq_);
    QVERIFY(opened.wait(60000));
    const Sequence* seq = w.sequenceView()->sequence();
    QVERIFY(seq);
    QCOMPARE(w.playback()->frameCount(), static_cast<int>(seq->lidarFrameCount()));
    QVERIFY(w.timeline()->lanes().size() >= 2);  // LiDAR and video
    QCOMPARE(w.timeline()->lanes()[0].instants.size(), seq->lidarFrameCount());

    // Frame 0 arrives in the 3D layer and the video pane.
    QTRY_COMPARE_WITH_TIMEOUT(w.sequenceView()->shownLidarFrame(), 0, 10000);
    QTRY_COMPARE_WITH_TIMEOUT(w.videoPane()->frameIndex(), 0, 10000);

    // Step with the keyboard actions: F forward, Shift+F ten forward, D back.
    w.actions()->action("play.next")->trigger();
    w.actions()->action("play.next10")->trigger();
    w.actions()->action("play.prev")->trigger();
    QCOMPARE(w.playback()->currentFrame(), 10);
    QTRY_COMPARE_WITH_TIMEOUT(w.sequenceView()->shownLidarFrame(), 10, 10000);
    QCOMPARE(w.sequenceView()->lidarLayer()->pointCount(), seq->lidarFrame(10)->size());
    const int wantVideo = w.sequenceView()->videoFrameForTime(seq->lidarTimes()[10]);
    QVERIFY(wantVideo > 0);
    QCOMPARE(w.sequenceView()->videoFrameForCurrentTime(), wantVideo);
    QTRY_COMPARE_WITH_TIMEOUT(w.videoPane()->frameIndex(), wantVideo, 10000);
    // The pane shows exactly that frame of the file.
    VideoReader reader(seq->layout().video);
    const ImageRgb8 truth = reader.frame(wantVideo);
    const QImage shown = w.videoPane()->image();
    QCOMPARE(shown.width(), truth.width);
    QCOMPARE(shown.height(), truth.height);
    const QColor c = shown.pixelColor(truth.width / 2, truth.height / 2);
    const std::uint8_t* p = truth.row(truth.height / 2) + 3 * (truth.width / 2);
    QCOMPARE(c.red(), int(p[0]));
    QCOMPARE(c.green(), int(p[1]));
    QCOMPARE(c.blue(), int(p[2]));
    QCOMPARE(w.inspector()->value("Frame", "LiDAR frame"),
             QString("10 / %1").arg(seq->lidarFrameCount()));

    // Scrubbing on the timeline moves every pane.
    const double t = seq->lidarTimes()[40];
    emit w.timeline()->scrubbed(t + 0.001);
    QCOMPARE(w.playback()->currentFrame(), 40);
    QTRY_COMPARE_WITH_TIMEOUT(w.sequenceView()->shownLidarFrame(), 40, 10000);
    QCOMPARE(w.timeline()->playheadTime(), t);
    w.actions()->action("play.end")->trigger();
    QCOMPARE(w.playback()->currentFrame(), w.playback()->frameCount() - 1);
    w.close();
  }

  // A LiDAR frame whose PCD is missing is a gap: stepping onto it shows no points (not the
  // previous frame's scan, as a new user found), the inspector says so, and the timeline marks
  // it on its own lane.
  void aGapFrameShowsNoPointsAndSaysSo() {
    const std::filesystem::path gapSeq = dir_->path() / "gap_seq";
    std::filesystem::copy(seq_.toStdString(), gapSeq, std::filesystem::copy_options::recursive);
    std::vector<std::filesystem::path> pcds;
    for (const auto& e :
         std::filesystem::directory_iterator(gapSeq / "lidar_data" / "lidar_frames_rot"))
      pcds.push_back(e.path());
    std::sort(pcds.begin(), pcds.end());
    std::filesystem::remove(pcds[20]);
    app::MainWindow w;
    w.show();
    QSignalSpy opened(&w, &app::MainWindow::sequenceOpened);
    w.openSequence(QString::fromStdString(gapSeq.string()));
    QVERIFY(opened.wait(60000));
    const Sequence* seq = w.sequenceView()->sequence();
    QCOMPARE(seq->lidarTimeline().gaps, std::vector<std::size_t>{20});
    bool gapLane = false;
    for (const auto& lane : w.timeline()->lanes())
      gapLane = gapLane || (lane.id == "lidar.gaps" && lane.instants.size() == 1);
    QVERIFY(gapLane);
    w.playback()->setCurrentFrame(19);
    QTRY_COMPARE_WITH_TIMEOUT(w.sequenceView()->shownLidarFrame(), 19, 10000);
    QVERIFY(w.sequenceView()->lidarLayer()->pointCount() > 0);
    w.actions()->action("play.next")->trigger();
    QTRY_COMPARE_WITH_TIMEOUT(w.sequenceView()->shownLidarFrame(), 20, 10000);
    QCOMPARE(w.sequenceView()->lidarLayer()->pointCount(), std::size_t(0));
    QVERIFY(w.inspector()->value("Frame", "file").contains("gap"));
    w.actions()->action("play.next")->trigger();
    QTRY_COMPARE_WITH_TIMEOUT(w.sequenceView()->shownLidarFrame(), 21, 10000);
    QCOMPARE(w.sequenceView()->lidarLayer()->pointCount(), seq->lidarFrame(21)->size());
    w.close();
  }

  // A step changes what the panes show, never their sizes: the window must not lay its
  // docks out again (the status bar's frame readout, a QLabel sized by its text, did so on
  // every step, and each time Qt made a QPropertyAnimation per dock: 14 a step).
  void steppingLaysOutNoDockAgain() {
    app::MainWindow w;
    w.resize(1200, 800);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QSignalSpy extras(w.reviewPanes(), &app::ReviewPanesController::extrasLoaded);
    QSignalSpy loaded(w.sequenceView()->sceneLayers(), &app::SceneLayersController::dataLoaded);
    w.openSequence(seq_);
    QVERIFY(extras.count() > 0 || extras.wait(60000));
    QVERIFY(loaded.count() > 0 || loaded.wait(60000));
    w.playback()->setCurrentFrame(10);  // two-digit frames from here on
    QTRY_COMPARE_WITH_TIMEOUT(w.sequenceView()->shownLidarFrame(), 10, 10000);
    QTest::qWait(300);  // what the opening laid out has settled
    LayoutWatch watch(&w);
    qApp->installEventFilter(&watch);
    for (int f = 11; f <= 20; ++f) {
      w.actions()->action("play.next")->trigger();
      QTRY_COMPARE_WITH_TIMEOUT(w.sequenceView()->shownLidarFrame(), f, 10000);
      QTRY_COMPARE_WITH_TIMEOUT(w.videoPane()->frameIndex(),
                                w.sequenceView()->videoFrameForCurrentTime(), 10000);
    }
    QTest::qWait(100);  // posted layout requests and deferred deletes delivered
    qApp->removeEventFilter(&watch);
    QCOMPARE(watch.windowLayouts, 0);
    QCOMPARE(watch.animations, 0);
    // The readout shows the whole frame and time.
    auto* readout = w.findChild<ui::SteadyLabel*>("frameReadout");
    QVERIFY(readout);
    QVERIFY(readout->text().startsWith(QString("frame 20 / %1").arg(w.playback()->frameCount())));
    QVERIFY(readout->width() >= readout->sizeHint().width());
  }

  void bookmarksAreUndoableAndSurviveARestart() {
    const std::filesystem::path projectFile = (dir_->path() / "bookmarks.s4dproj");
    {
      app::MainWindow w;
      w.setProjectFileOverride(QString::fromStdString(projectFile.string()));
      QSignalSpy opened(&w, &app::MainWindow::sequenceOpened);
      w.openSequence(seq_);
      QVERIFY(opened.wait(60000));
      QVERIFY(w.project());
      w.playback()->setCurrentFrame(12);
      w.actions()->action("review.bookmark")->trigger();
      w.playback()->setCurrentFrame(30);
      w.actions()->action("review.bookmark")->trigger();
      QCOMPARE(w.project()->bookmarkFrames(), (std::vector<int>{12, 30}));
      QCOMPARE(w.timeline()->lanes().back().name, QString("Bookmarks"));
      QCOMPARE(w.timeline()->lanes().back().instants.size(), std::size_t(2));
      QVERIFY(w.actions()->action("edit.undo")->text().contains("Bookmark frame 30"));
      w.actions()->action("edit.undo")->trigger();
      QCOMPARE(w.project()->bookmarkFrames(), (std::vector<int>{12}));
      w.actions()->action("edit.redo")->trigger();
      QCOMPARE(w.project()->bookmarkFrames(), (std::vector<int>{12, 30}));
      w.actions()->action("edit.undo")->trigger();  // leave one undone step: redo must survive too
      w.playback()->setCurrentFrame(0);
      w.actions()->action("review.nextBookmark")->trigger();
      QCOMPARE(w.playback()->currentFrame(), 12);
    }
    // A new studio on the same project: the edits and the undo history are there.
    app::MainWindow w;
    w.setProjectFileOverride(QString::fromStdString(projectFile.string()));
    QSignalSpy opened(&w, &app::MainWindow::sequenceOpened);
    w.openSequence(seq_);
    QVERIFY(opened.wait(60000));
    QVERIFY(w.project());
    QCOMPARE(w.project()->bookmarkFrames(), (std::vector<int>{12}));
    QVERIFY(w.actions()->action("edit.redo")->isEnabled());
    w.actions()->action("edit.redo")->trigger();
    QCOMPARE(w.project()->bookmarkFrames(), (std::vector<int>{12, 30}));
    w.actions()->action("edit.undo")->trigger();
    w.actions()->action("edit.undo")->trigger();
    QVERIFY(w.project()->bookmarkFrames().empty());
  }

  void shortcutConflictsAreRefused() {
    app::MainWindow w;
    const QString problem = w.actions()->setShortcut("play.next", QKeySequence(Qt::Key_D));
    QVERIFY(problem.contains("Previous frame"));
    QCOMPARE(w.actions()->action("play.next")->shortcut(), QKeySequence(Qt::Key_F));
    QVERIFY(w.actions()->setShortcut("play.next", QKeySequence(Qt::Key_J)).isEmpty());
    QCOMPARE(w.actions()->action("play.next")->shortcut(), QKeySequence(Qt::Key_J));
    QVERIFY(w.actions()->setShortcut("play.next", QKeySequence(Qt::Key_F)).isEmpty());
    w.actions()->action("help.shortcuts")->trigger();
    QTRY_VERIFY(w.findChild<QDialog*>("shortcutsDialog"));
  }

  // Qt runs neither an action nor a menu when they share a key ("Ambiguous shortcut
  // overload"): Alt+J once fitted no clocks because the Jobs menu owned it.
  void noShortcutIsTakenTwiceOrIsAMenuMnemonic() {
    app::MainWindow w;
    QMap<QKeySequence, QString> owner;
    for (QAction* a : w.actions()->actions())
      for (const QKeySequence& key : a->shortcuts()) {
        QVERIFY2(!owner.contains(key), qPrintable(key.toString() + " is the shortcut of both " +
                                                  owner.value(key) + " and " + a->objectName()));
        owner.insert(key, a->objectName());
        QVERIFY2(w.actions()->menuForMnemonic(key).isEmpty(),
                 qPrintable(a->objectName() + "'s " + key.toString() + " opens the " +
                            w.actions()->menuForMnemonic(key) + " menu"));
      }
    QCOMPARE(w.actions()->menuForMnemonic(QKeySequence("Alt+J")), QString("Jobs"));
    const QString problem = w.actions()->setShortcut("play.next", QKeySequence("Alt+J"));
    QVERIFY2(problem.contains("Jobs menu"), qPrintable(problem));
    QCOMPARE(w.actions()->action("play.next")->shortcut(), QKeySequence(Qt::Key_F));
  }

  // A key stored before a menu took its mnemonic (or edited by hand) is loaded while the
  // controllers build their menus one by one: once the window is built it must not hold.
  void aStoredShortcutThatOpensAMenuIsDroppedOnceTheMenusExist() {
    QStringList mnemonics;
    {
      app::MainWindow w;
      for (const QMenuBar* bar : w.findChildren<QMenuBar*>())
        for (const QAction* menu : bar->actions())
          if (const QKeySequence k = QKeySequence::mnemonic(menu->text()); !k.isEmpty())
            mnemonics << k.toString(QKeySequence::PortableText);
    }
    QVERIFY(mnemonics.size() >= 8);
    for (const QString& key : mnemonics) {
      QSettings().setValue("shortcuts/play.next", key);
      app::MainWindow w;
      QCOMPARE(w.actions()->action("play.next")->shortcut(), QKeySequence(Qt::Key_F));
    }
    QSettings().remove("shortcuts/play.next");
  }

  void badFolderGivesAClearError() {
    app::MainWindow w;
    w.show();
    QSignalSpy failed(&w, &app::MainWindow::sequenceFailed);
    w.openSequence(QString::fromStdString((dir_->path() / "missing").string()));
    QVERIFY(failed.wait(10000));
    QVERIFY(failed.at(0).at(0).toString().contains("missing"));
    auto* box = w.findChild<QMessageBox*>("errorBox");
    QVERIFY(box);
    QVERIFY(box->text().contains("not a directory"));
    QVERIFY(!w.sequenceView()->sequence());
  }
};

QTEST_MAIN(MainWindowTest)
#include "test_main_window.moc"
