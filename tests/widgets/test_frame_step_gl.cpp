// The real main window under xvfb (xcb, OpenGL 3D view) stepping frame by frame on a
// generated sequence: after each step (the F key's action) the LiDAR frame, the bodies, the
// performer points, the frustum, the video frame, its overlay and the plots' playhead all
// show the playhead's frame (video: the frame its clock model gives), and the 3D view
// draws without VTK errors. Each step is timed until the last pane is updated and the 3D
// view has drawn it (wall clock, GUI-thread CPU and process CPU), the 3D view's own GL draw
// separately, and the GUI thread's CPU is broken down by receiver and event. A scripted
// scrub prints the longest event-loop stall. Timings are printed, never asserted.
// S4D_MEASURE_SEQUENCE=DIR measures another sequence (e.g. a 1080p, 130k-point one).
#include <time.h>

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkNew.h>
#include <vtkRenderWindow.h>
#include <QAction>
#include <QApplication>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QSignalSpy>
#include <QTest>
#include <QTimer>
#include <algorithm>
#include <cmath>

#include "app/window/action_registry.h"
#include "app/window/main_window.h"
#include "app/window/review_panes_controller.h"
#include "app/window/scene_layers_controller.h"
#include "app/window/sequence_view_controller.h"
#include "core/sequence/sequence.h"
#include "core/synth/generator.h"
#include "core/synth/synth_options.h"
#include "gui_thread_profile.h"
#include "tests/support/test_support.h"
#include "vtk_error_guard.h"
#include "widgets/common/composite_gate.h"
#include "widgets/layers/body_mesh_layer.h"
#include "widgets/layers/camera_frustum_layer.h"
#include "widgets/layers/human_points_layer.h"
#include "widgets/layers/point_cloud_layer.h"
#include "widgets/layers/scene_map_layer.h"
#include "widgets/panels/plot_panel.h"
#include "widgets/timeline/playback_controller.h"
#include "widgets/timeline/timeline_widget.h"
#include "widgets/video/video_pane.h"
#include "widgets/viewport/interaction_detail.h"
#include "widgets/viewport/viewport_widget.h"
#include "widgets/viewport/vtk_gl_widget.h"

using namespace s4d;

namespace {

double cpuMs(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

test::ProfilingApplication* profilingApp() {
  return static_cast<test::ProfilingApplication*>(QCoreApplication::instance());
}

// The GUI thread's CPU per step by receiver and event, largest first (what to cut next).
void printProfile(const char* what, int steps, double directMs) {
  QString text = QString("%1: GUI-thread CPU per step by receiver:event: step call %2 ms")
                     .arg(what)
                     .arg(directMs / steps, 0, 'f', 2);
  int shown = 0;
  for (const auto& c : profilingApp()->profile()) {
    if (++shown > 14 || c.ms / steps < 0.05) break;
    text += QString("; %1 %2 (%3x)")
                .arg(QString::fromStdString(c.key))
                .arg(c.ms / steps, 0, 'f', 2)
                .arg(static_cast<double>(c.count) / steps, 0, 'f', 1);
  }
  qInfo("%s", qPrintable(text));
}

// A stall is an outermost GUI-thread event (or a gap between two) of this wall time or more.
constexpr double kStallMs = 100;

// What ran on the GUI thread in each stall, longest first: wall and GUI-thread CPU (wall far
// above CPU: the thread waited, e.g. for the GL rasterizer's threads or a lock).
void printSlowEvents(const char* what) {
  std::vector<test::ProfilingApplication::SlowEvent> slow = profilingApp()->slowEvents();
  std::sort(slow.begin(), slow.end(),
            [](const auto& a, const auto& b) { return a.wallMs > b.wallMs; });
  QString text =
      QString("%1: %2 GUI-thread stalls of %3 ms or more").arg(what).arg(slow.size()).arg(kStallMs);
  for (std::size_t i = 0; i < slow.size() && i < 12; ++i)
    text += QString("; %1 at %2 s: %3 ms wall, %4 ms CPU")
                .arg(QString::fromStdString(slow[i].key))
                .arg(slow[i].atMs / 1000, 0, 'f', 2)
                .arg(slow[i].wallMs, 0, 'f', 0)
                .arg(slow[i].cpuMs, 0, 'f', 0);
  qInfo("%s", qPrintable(text));
}

// Each thread's CPU between two snapshots (by name), largest first.
void printThreadCpu(const char* what, const std::map<std::string, double>& before,
                    const std::map<std::string, double>& after) {
  std::vector<std::pair<double, std::string>> used;
  for (const auto& [name, ms] : after) {
    const auto b = before.find(name);
    used.emplace_back(ms - (b == before.end() ? 0.0 : b->second), name);
  }
  std::sort(used.rbegin(), used.rend());
  QString text = QString("%1: CPU by thread").arg(what);
  for (const auto& [ms, name] : used)
    if (ms > 0) text += QString("; %1 %2 ms").arg(QString::fromStdString(name)).arg(ms, 0, 'f', 0);
  qInfo("%s", qPrintable(text));
}

struct Stats {
  std::vector<double> values;
  double mean() const {
    double s = 0;
    for (double v : values) s += v;
    return values.empty() ? 0 : s / static_cast<double>(values.size());
  }
  double max() const {
    return values.empty() ? 0 : *std::max_element(values.begin(), values.end());
  }
  double median() const {
    if (values.empty()) return 0;
    std::vector<double> v = values;
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
  }
};

// Points the 3D view draws now (the LiDAR frame and the scene map), and in all.
std::size_t drawnPoints(app::MainWindow& w) {
  app::SceneLayersController* layers = w.sequenceView()->sceneLayers();
  return w.sequenceView()->lidarLayer()->drawnCount() +
         layers->sceneMap()->cloudLayer()->drawnCount();
}
std::size_t allPoints(app::MainWindow& w) {
  app::SceneLayersController* layers = w.sequenceView()->sceneLayers();
  return w.sequenceView()->lidarLayer()->pointCount() + layers->sceneMap()->pointCount();
}

// One real draw of the 3D view (render requested, shown on screen): wall and GUI-thread CPU.
void timeOneDraw(ui::ViewportWidget* viewport, Stats& wall, Stats& cpu) {
  QSignalSpy drawn(viewport, &ui::ViewportWidget::rendered);
  QElapsedTimer clock;
  const double gui0 = cpuMs(CLOCK_THREAD_CPUTIME_ID);
  clock.start();
  viewport->requestRender();
  if (drawn.wait(20000)) {
    wall.values.push_back(clock.nsecsElapsed() * 1e-6);
    cpu.values.push_back(cpuMs(CLOCK_THREAD_CPUTIME_ID) - gui0);
  }
}

// Counts the 3D view's draws: rendered() fires on every composite of the window, VTK's
// EndEvent once per draw.
struct DrawCounter {
  explicit DrawCounter(ui::ViewportWidget* viewport) : window(viewport->renderWindow()) {
    command->SetClientData(&count);
    command->SetCallback(
        [](vtkObject*, unsigned long, void* n, void*) { ++*static_cast<long*>(n); });
    observer = window->AddObserver(vtkCommand::EndEvent, command);
  }
  ~DrawCounter() { window->RemoveObserver(observer); }
  vtkRenderWindow* window;
  vtkNew<vtkCallbackCommand> command;
  unsigned long observer = 0;
  long count = 0;
};

}  // namespace

class FrameStepGlTest : public QObject {
  Q_OBJECT
  std::unique_ptr<test::TempDir> dir_;
  QString seq_;
  CountingOutputWindow* vtkErrors_ = nullptr;

  // The main window at 1600 x 1000 on the test sequence, with the boxes, LiDAR and mesh
  // overlays on, once its layers and the review panes' extras are loaded.
  void openWindow(app::MainWindow& w, const char* projectName) {
    w.setProjectFileOverride(QString::fromStdString((dir_->path() / projectName).string()));
    w.resize(1600, 1000);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QSignalSpy extras(w.reviewPanes(), &app::ReviewPanesController::extrasLoaded);
    QSignalSpy loaded(w.sequenceView()->sceneLayers(), &app::SceneLayersController::dataLoaded);
    w.openSequence(seq_);
    QVERIFY(extras.count() > 0 || extras.wait(120000));
    QVERIFY(loaded.count() > 0 || loaded.wait(120000));
    for (const char* id : {"overlay.boxes", "overlay.lidar", "overlay.mesh"})
      w.actions()->action(id)->setChecked(true);
  }

 private slots:
  void initTestCase() {
    vtkErrors_ = installVtkErrorGuard();
    QCOMPARE(QGuiApplication::platformName(), QString("xcb"));
    dir_ = std::make_unique<test::TempDir>("framestep");
    seq_ = qEnvironmentVariable("S4D_MEASURE_SEQUENCE");
    if (seq_.isEmpty()) {
      NullJobContext job;
      seq_ = QString::fromStdString(
          synth::generateCapture(synth::lightSynthOptions(6.0), dir_->path() / "seq", job)
              .sequenceDir.string());
    }
  }

  void everyPaneShowsTheSteppedFrame() {
    app::MainWindow w;
    openWindow(w, "step.s4dproj");
    if (QTest::currentTestFailed()) return;
    app::SceneLayersController* layers = w.sequenceView()->sceneLayers();
    const Sequence* seq = w.sequenceView()->sequence();
    const int frames = static_cast<int>(seq->lidarFrameCount());
    QVERIFY(frames > 40);
    const auto* data = layers->data();
    QVERIFY(data && !data->imu.empty());

    app::SequenceViewController* view = w.sequenceView();
    app::ReviewPanesController* panes = w.reviewPanes();
    const bool hasVideo = !seq->layout().video.empty();
    // Every pane on `frame`: the condition the step waits for.
    auto settled = [&](int frame, int video) {
      const bool body = data->imu.rowAt(frame) < 0 || layers->imuBody()->frame() == frame;
      return view->shownLidarFrame() == frame && body && layers->humanPoints()->frame() == frame &&
             layers->frustum()->frame() == frame && panes->overlayLidarFrame() == frame &&
             (!hasVideo ||
              (w.videoPane()->frameIndex() == video && panes->overlayVideoFrame() == video));
    };
    w.playback()->setCurrentFrame(10);
    QTRY_VERIFY_WITH_TIMEOUT(settled(10, view->videoFrameForCurrentTime()), 30000);
    w.viewport()->grabImage();
    // While stepping the view draws the interaction level: a measured sequence keeps the
    // default budget; the light one is thinned to half its points so the limit is exercised.
    ui::InteractionDetail* detail = layers->interactionDetail();
    QVERIFY(detail);
    if (qEnvironmentVariableIsEmpty("S4D_MEASURE_SEQUENCE")) {
      ui::InteractionDetailOptions o = detail->options();
      o.pointBudget = allPoints(w) / 2;
      detail->setOptions(o);
    }
    const std::size_t budget = detail->options().pointBudget;
    DrawCounter draws(w.viewport());
    QAction* next = w.actions()->action("play.next");
    ui::CompositeGate* gate = view->compositeGate();
    QVERIFY(gate);
    const bool measuring = !qEnvironmentVariableIsEmpty("S4D_MEASURE_SEQUENCE");
    // The light sequence's steps must each compose the window exactly once: a deadline no
    // step reaches even on a loaded machine makes that independent of timing. A measured
    // sequence keeps the studio's deadline.
    if (!measuring) view->setStepDeadlineMs(20000);

    // One step (the F key's action) until every pane has the frame (`settledMs`, when the
    // last piece came in: the composite and the 3D view's draw not included) and the 3D view has
    // drawn it (`shownMs`); window composites counted as the 3D view's rendered() (it follows every
    // composite of the window).
    struct StepRun {
      Stats settledMs, shownMs, guiCpu, processCpu, composites;
      long draws = 0;
      double directMs = 0;  // the step calls themselves (not inside an event)
      // When each piece of the slowest step came in (ms after the step; -1: before the wait).
      double slowestMs = -1, slowLidar = -1, slowVideo = -1, slowBodies = -1, slowOverlay = -1;
    };
    auto runStep = [&](int frame, StepRun& run) {
      QElapsedTimer clock;
      const double gui0 = cpuMs(CLOCK_THREAD_CPUTIME_ID), proc0 = cpuMs(CLOCK_PROCESS_CPUTIME_ID);
      const long draws0 = draws.count;
      QSignalSpy composed(w.viewport(), &ui::ViewportWidget::rendered);
      clock.start();
      next->trigger();
      run.directMs += cpuMs(CLOCK_THREAD_CPUTIME_ID) - gui0;
      QCOMPARE(w.playback()->currentFrame(), frame);
      const int video = view->videoFrameForCurrentTime();
      double atLidar = -1, atVideo = -1, atBodies = -1, atOverlay = -1;
      // The moment the last piece came in, not when the loop returns: after quit() the loop
      // still delivers what was posted with the last piece (the composite and the 3D draw).
      double settledMs = clock.nsecsElapsed() * 1e-6;
      if (!settled(frame, video)) {
        QEventLoop loop;
        auto check = [&] {
          if (!settled(frame, video)) return;
          settledMs = clock.nsecsElapsed() * 1e-6;
          loop.quit();
        };
        auto piece = [&](double& at) {
          return [&at, &check, &clock] {
            at = clock.nsecsElapsed() * 1e-6;
            check();
          };
        };
        QMetaObject::Connection c[4] = {
            connect(view, &app::SequenceViewController::lidarFrameShown, &loop, piece(atLidar)),
            connect(view, &app::SequenceViewController::videoFrameShown, &loop, piece(atVideo)),
            connect(layers, &app::SceneLayersController::bodiesShown, &loop, piece(atBodies)),
            connect(panes, &app::ReviewPanesController::overlayShown, &loop, piece(atOverlay))};
        QTimer::singleShot(20000, &loop, &QEventLoop::quit);
        loop.exec();
        for (auto& conn : c) disconnect(conn);
      }
      run.settledMs.values.push_back(settledMs);
      if (settledMs > run.slowestMs) {
        run.slowestMs = settledMs;
        run.slowLidar = atLidar, run.slowVideo = atVideo, run.slowBodies = atBodies;
        run.slowOverlay = atOverlay;
      }
      if (w.viewport()->renderPending()) {  // until the 3D view has shown the frame too
        QSignalSpy drawn(w.viewport(), &ui::ViewportWidget::rendered);
        drawn.wait(20000);
      }
      run.shownMs.values.push_back(clock.nsecsElapsed() * 1e-6);
      run.guiCpu.values.push_back(cpuMs(CLOCK_THREAD_CPUTIME_ID) - gui0);
      run.composites.values.push_back(static_cast<double>(composed.count()));
      run.draws += draws.count - draws0;
      // Stepping is moving: the frame and the map together draw within the budget.
      if (detail->moving())
        QVERIFY2(drawnPoints(w) <= budget,
                 qPrintable(QString("%1 points drawn while stepping, budget %2")
                                .arg(drawnPoints(w))
                                .arg(budget)));
      run.processCpu.values.push_back(cpuMs(CLOCK_PROCESS_CPUTIME_ID) - proc0);
      QVERIFY2(settled(frame, video),
               qPrintable(QString("frame %1: lidar %2 body %3 points %4 frustum %5 overlay %6/%7 "
                                  "video %8 (want %9)")
                              .arg(frame)
                              .arg(view->shownLidarFrame())
                              .arg(layers->imuBody()->frame())
                              .arg(layers->humanPoints()->frame())
                              .arg(layers->frustum()->frame())
                              .arg(panes->overlayLidarFrame())
                              .arg(panes->overlayVideoFrame())
                              .arg(w.videoPane()->frameIndex())
                              .arg(video)));
      QCOMPARE(panes->plotPanel()->playheadTime(), w.playback()->currentTime());
    };
    auto printRun = [&](const char* what, const StepRun& run, int steps) {
      qInfo(
          "frame step %s over %d steps (%zu-point frames, %s video): every pane's data in after "
          "median %.1f ms, max %.1f ms wall, shown by the 3D view too after median %.1f ms, "
          "mean %.1f ms, max %.1f ms; window composites per step mean %.2f, max %.0f; 3D draws "
          "per step %.2f; GUI thread CPU mean %.1f ms max %.1f ms; process CPU (all threads) "
          "mean %.1f ms",
          what, steps, seq->lidarFrame(11)->size(),
          hasVideo ? qPrintable(QString("%1x%2")
                                    .arg(w.videoPane()->image().width())
                                    .arg(w.videoPane()->image().height()))
                   : "no",
          run.settledMs.median(), run.settledMs.max(), run.shownMs.median(), run.shownMs.mean(),
          run.shownMs.max(), run.composites.mean(), run.composites.max(),
          static_cast<double>(run.draws) / steps, run.guiCpu.mean(), run.guiCpu.max(),
          run.processCpu.mean());
      qInfo(
          "frame step %s, slowest step (%.1f ms): pieces in after LiDAR %.1f, video %.1f, "
          "bodies %.1f, overlay %.1f ms (-1: in before the wait)",
          what, run.slowestMs, run.slowLidar, run.slowVideo, run.slowBodies, run.slowOverlay);
    };

    int frame = 10;
    // The old behaviour for comparison (printed only): the gate off, each pane composing the
    // window when its piece arrives.
    const int steps = std::min(40, frames - 12);
    const int ungatedSteps = std::max(0, std::min(measuring ? 20 : 4, frames - 12 - steps));
    if (ungatedSteps > 0) {
      StepRun ungated;
      gate->setEnabled(false);
      profilingApp()->startProfile();
      for (int i = 0; i < ungatedSteps && !QTest::currentTestFailed(); ++i)
        runStep(++frame, ungated);
      profilingApp()->stopProfile();
      gate->setEnabled(true);
      if (QTest::currentTestFailed()) return;
      printProfile("frame step, gate off", ungatedSteps, ungated.directMs);
      printRun("(gate off)", ungated, ungatedSteps);
    }
    StepRun gated;
    const long gateComposites0 = gate->composites();
    profilingApp()->startProfile();
    for (int i = 0; i < steps && !QTest::currentTestFailed(); ++i) runStep(++frame, gated);
    profilingApp()->stopProfile();
    if (QTest::currentTestFailed()) return;
    printProfile("frame step", steps, gated.directMs);
    printRun("(gated)", gated, steps);
    qInfo("composite gate: %.2f composites per step let through",
          static_cast<double>(gate->composites() - gateComposites0) / steps);
    // Each step composes the window once, when its last piece is in (the timeline, plots,
    // video frame, overlay and 3D view together), not once per piece as it arrives.
    if (!measuring)
      for (std::size_t i = 0; i < gated.composites.values.size(); ++i)
        QVERIFY2(gated.composites.values[i] == 1,
                 qPrintable(QString("step %1 composed the window %2 times")
                                .arg(i + 1)
                                .arg(gated.composites.values[i])));

    // The interaction level against the rest level (and the whole cloud, uncapped), each
    // drawn for real a few times.
    Stats restWall, restCpu, coarseWall, coarseCpu, fullWall, fullCpu;
    const std::size_t coarsePoints = drawnPoints(w), stepBudget = detail->budget();
    for (int k = 0; k < 6; ++k) {
      detail->moved();
      timeOneDraw(w.viewport(), coarseWall, coarseCpu);
    }
    detail->rest();
    QVERIFY(!detail->moving());
    // At rest: every point again, up to the rest budget.
    const std::size_t restPoints = drawnPoints(w), restBudget = detail->options().restPointBudget;
    QVERIFY(restPoints >= std::min(allPoints(w), detail->options().minRestPointBudget / 2));
    QVERIFY2(restPoints == allPoints(w) || (restBudget > 0 && restPoints <= restBudget),
             qPrintable(QString("%1 of %2 points at rest, rest budget %3")
                            .arg(restPoints)
                            .arg(allPoints(w))
                            .arg(restBudget)));
    for (int k = 0; k < 4; ++k) timeOneDraw(w.viewport(), restWall, restCpu);
    const std::size_t restBudgetNow = detail->restBudget();
    if (restPoints < allPoints(w)) {
      ui::InteractionDetailOptions o = detail->options();
      o.restPointBudget = 0;
      detail->setOptions(o);
      QCOMPARE(drawnPoints(w), allPoints(w));
      for (int k = 0; k < 3; ++k) timeOneDraw(w.viewport(), fullWall, fullCpu);
    }
    qInfo(
        "3D draw (requested until shown): interaction level %zu points (adapted budget %zu) "
        "median %.1f ms wall, %.1f ms GUI CPU; rest level %zu points (rest budget %zu) median "
        "%.1f ms wall, %.1f ms GUI CPU; all %zu points median %.1f ms wall, %.1f ms GUI CPU",
        coarsePoints, stepBudget, coarseWall.median(), coarseCpu.median(), restPoints,
        restBudgetNow, restWall.median(), restCpu.median(), allPoints(w), fullWall.median(),
        fullCpu.median());
    QVERIFY(!w.viewport()->grabImage().isNull());
    QCOMPARE(vtkErrors_->errors, 0);
  }

  // Scrubs back and forth across the whole timeline at 60 Hz (the timeline's scrub signal,
  // as a mouse drag emits it) for 3 s (10 s with S4D_MEASURE=1) and prints the longest
  // event-loop stall; then every pane must catch up with where the scrub stopped.
  void scrubbingKeepsTheEventLoopResponsive() {
    app::MainWindow w;
    openWindow(w, "scrub.s4dproj");
    if (QTest::currentTestFailed()) return;
    app::SceneLayersController* layers = w.sequenceView()->sceneLayers();
    const std::vector<double>& times = w.playback()->frameTimes();
    QVERIFY(times.size() > 20);
    const double begin = times.front(), end = times.back();
    const double seconds = qEnvironmentVariableIntValue("S4D_MEASURE") ? 10.0 : 3.0;
    // The opened window's first full-detail draw is not part of the scrub: the open is a
    // move, and its rest draw comes restMs after it (later while the first video frame is
    // on its way).
    QTRY_VERIFY_WITH_TIMEOUT(w.sequenceView()->shownLidarFrame() == 0 &&
                                 !layers->interactionDetail()->moving() &&
                                 !w.viewport()->renderPending(),
                             30000);
    QTest::qWait(200);
    ui::TimelineWidget* timeline = w.timeline();
    test::StallMeter stall;
    QElapsedTimer clock;
    QTimer mouse;
    mouse.setInterval(16);
    long moves = 0;
    double lastTime = begin;
    connect(&mouse, &QTimer::timeout, [&] {
      // A triangle wave: the whole timeline in 2.5 s, then back.
      const double phase = std::fmod(clock.nsecsElapsed() * 1e-9 / 2.5, 2.0);
      lastTime = begin + (end - begin) * (phase < 1.0 ? phase : 2.0 - phase);
      emit timeline->scrubbed(lastTime);
      ++moves;
    });
    QSignalSpy lidarShown(w.sequenceView(), &app::SequenceViewController::lidarFrameShown);
    QSignalSpy videoShown(w.sequenceView(), &app::SequenceViewController::videoFrameShown);
    DrawCounter drawn(w.viewport());
    // The points each 3D draw starts with. The scrub's first draw keeps to the budget the
    // earlier moving draws left (the window's open was the first, its time swollen by the
    // uploads): with the budget starting at its ceiling it was the scrub's longest stall.
    struct DrawPoints {
      app::MainWindow* w;
      std::vector<std::size_t> points;
    } drawPoints{&w, {}};
    vtkNew<vtkCallbackCommand> onDraw;
    onDraw->SetClientData(&drawPoints);
    onDraw->SetCallback([](vtkObject*, unsigned long, void* d, void*) {
      auto* x = static_cast<DrawPoints*>(d);
      x->points.push_back(drawnPoints(*x->w));
    });
    vtkRenderWindow* renderWindow = w.viewport()->renderWindow();
    const unsigned long drawObserver = renderWindow->AddObserver(vtkCommand::StartEvent, onDraw);
    const std::size_t firstBudget = layers->interactionDetail()->budget();
    const double gui0 = cpuMs(CLOCK_THREAD_CPUTIME_ID);
    clock.start();
    stall.start();
    const std::map<std::string, double> threads0 = test::threadCpuByName();
    profilingApp()->startSlowLog(kStallMs);
    mouse.start();
    // The studio's own event loop, not QTest::qWait: that sleeps 10 ms whenever no event is
    // pending, so timers and queued results wait for the sleep to end (measured: about 4 s
    // of the 10 s in nanosleep, and 340-390 of the 600 mouse moves).
    {
      QEventLoop loop;
      QTimer::singleShot(static_cast<int>(seconds * 1000), &loop, &QEventLoop::quit);
      loop.exec();
    }
    mouse.stop();
    profilingApp()->stopSlowLog();
    stall.stop();
    renderWindow->RemoveObserver(drawObserver);
    printSlowEvents("scrub");
    QString firstDraws;
    for (std::size_t i = 0; i < drawPoints.points.size() && i < 6; ++i)
      firstDraws += QString(" %1").arg(drawPoints.points[i]);
    qInfo("scrub: points of the first 3D draws:%s (starting budget %zu)", qPrintable(firstDraws),
          firstBudget);
    QVERIFY(!drawPoints.points.empty());
    QVERIFY2(drawPoints.points.front() <= firstBudget,
             qPrintable(QString("the scrub's first draw drew %1 points, starting budget %2")
                            .arg(drawPoints.points.front())
                            .arg(firstBudget)));
    printThreadCpu("scrub", threads0, test::threadCpuByName());
    const double wallMs = clock.nsecsElapsed() * 1e-6;
    const double guiMs = cpuMs(CLOCK_THREAD_CPUTIME_ID) - gui0;
    qInfo(
        "scrub %.1f s (%ld playhead moves, %zu-point frames): longest event-loop stall %.1f ms "
        "(%ld loop turns); GUI thread busy %.0f%% of the time; shown: %d LiDAR frames, %d video "
        "frames, %d 3D draws; moving budget %zu points, last moving draw %.1f ms",
        wallMs / 1000, moves, w.sequenceView()->sequence()->lidarFrame(0)->size(),
        stall.longestMs(), stall.ticks(), 100.0 * guiMs / wallMs,
        static_cast<int>(lidarShown.count()), static_cast<int>(videoShown.count()),
        static_cast<int>(drawn.count), layers->interactionDetail()->budget(),
        layers->interactionDetail()->lastDrawMs());
    QVERIFY(moves > 0);  // how many depends on the machine's load: printed, not asserted
    // Where the scrub stopped, every pane catches up.
    const int frame = w.playback()->currentFrame();
    QCOMPARE(frame, w.playback()->frameNearest(lastTime));
    app::SequenceViewController* view = w.sequenceView();
    QTRY_VERIFY_WITH_TIMEOUT(view->shownLidarFrame() == frame &&
                                 layers->humanPoints()->frame() == frame &&
                                 w.reviewPanes()->overlayLidarFrame() == frame &&
                                 (w.videoPane()->frameIndex() == view->videoFrameForCurrentTime()),
                             30000);
    // At rest the 3D view goes back to the rest level by itself: every point, up to the rest
    // budget (which the rest draws keep within about 90 ms).
    QTRY_VERIFY_WITH_TIMEOUT(!layers->interactionDetail()->moving(), 5000);
    // The rest budget adapts after each timed rest draw: the bound is its ceiling.
    const std::size_t restBudget = layers->interactionDetail()->options().restPointBudget;
    QVERIFY2(drawnPoints(w) == allPoints(w) || (restBudget > 0 && drawnPoints(w) <= restBudget),
             qPrintable(QString("%1 of %2 points at rest, rest budget %3")
                            .arg(drawnPoints(w))
                            .arg(allPoints(w))
                            .arg(restBudget)));
    // Even strides may draw up to half a layer's share less, never fewer.
    QVERIFY(drawnPoints(w) >=
            std::min(allPoints(w), layers->interactionDetail()->options().minRestPointBudget / 2));
    QCOMPARE(vtkErrors_->errors, 0);
  }
};

int main(int argc, char** argv) {
  ui::VtkGlWidget::prepareApplication();
  test::ProfilingApplication app(argc, argv);
  FrameStepGlTest test;
  return QTest::qExec(&test, argc, argv);
}
#include "test_frame_step_gl.moc"
