#include "app/window/main_window.h"

#include <QApplication>
#include <QCloseEvent>
#include <QDockWidget>
#include <QFileDialog>
#include <QInputDialog>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QSettings>
#include <QStatusBar>
#include <QThread>

#include "app/demo_sequence.h"
#include "app/jobs/job_runner.h"
#include "app/jobs/job_status_widget.h"
#include "app/project/project_session.h"
#include "app/window/action_registry.h"
#include "app/window/calibration_controller.h"
#include "app/window/capture_controller.h"
#include "app/window/evaluation_controller.h"
#include "app/window/export_controller.h"
#include "app/window/fit_controller.h"
#include "app/window/plugin_controller.h"
#include "app/window/review_panes_controller.h"
#include "app/window/scene_layers_controller.h"
#include "app/window/sequence_view_controller.h"
#include "app/window/shortcuts_dialog.h"
#include "app/window/sync_controller.h"
#include "app/window/track_edit_controller.h"
#include "core/base/log.h"
#include "core/base/version.h"
#include "core/project/undo_stack.h"
#include "core/sequence/sequence.h"
#include "core/video/video_frame_source.h"
#include "widgets/common/steady_label.h"
#include "widgets/panels/inspector_panel.h"
#include "widgets/panels/layer_panel.h"
#include "widgets/panels/log_panel.h"
#include "widgets/timeline/playback_controller.h"
#include "widgets/timeline/timeline_widget.h"
#include "widgets/video/video_pane.h"
#include "widgets/viewport/viewport_widget.h"

namespace s4d::app {

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setObjectName("mainWindow");
  setWindowTitle(tr("SLOPER4D Studio"));
  resize(1400, 900);
  jobs_ = new JobRunner(this, 2);
  playback_ = new ui::PlaybackController(this);
  createPanes();
  actions_ = new ActionRegistry(this);
  createActions();
  createMenus();
  actions_->loadUserShortcuts();
  sequenceView_ =
      new SequenceViewController(StudioPanes{viewport_, videoPane_, timeline_, inspector_,
                                             playback_, findChild<ui::LayerPanel*>("layerPanel")},
                                 this);
  sequenceView_->sceneLayers()->registerActions(*actions_);
  actions_->loadUserShortcuts();  // again, for the layer actions just added
  connect(sequenceView_->sceneLayers(), &SceneLayersController::statusMessage, this,
          [this](const QString& text, int ms) { statusBar()->showMessage(text, ms); });
  reviewPanes_ = new ReviewPanesController(
      this, actions_, jobs_, sequenceView_,
      StudioPanes{viewport_, videoPane_, timeline_, inspector_, playback_});
  new ExportController(this);      // File > Export Sequence... (Ctrl+E)
  new EvaluationController(this);  // Review > Evaluate against ground truth, Evaluation dock
  new FitController(this);         // Review > Fit segment (Ctrl+F), Fit dock
  new TrackEditController(
      this);                 // Tracks dock and menu: merge M, split Alt+M, accept A, performer P
  new SyncController(this);  // Sync dock and menu: detect Ctrl+J, mark K, fit clocks Ctrl+Alt+J
  new CalibrationController(
      this);                    // Calibration dock and menu: pick pairs Ctrl+K, solve Ctrl+Shift+K
  new CaptureController(this);  // Capture menu: map, trajectory check, detection, BVH to SMPL
  // The review docks share one tab group beside the plots: stacked, their minimum heights
  // made the window taller than a laptop screen and pushed the timeline off it.
  if (auto* plots = findChild<QDockWidget*>("plotDock")) {
    for (const char* name :
         {"fitDock", "evaluationDock", "tracksDock", "syncDock", "calibrationDock"})
      if (auto* d = findChild<QDockWidget*>(name)) tabifyDockWidget(plots, d);
    plots->raise();
  }
  statusBar()->addPermanentWidget(new JobStatusWidget(jobs_, this));
  frameLabel_ = new ui::SteadyLabel(this);
  frameLabel_->setObjectName("frameReadout");
  statusBar()->addPermanentWidget(frameLabel_);
  projectLabel_ = new QLabel(tr("no project"), this);
  projectLabel_->setObjectName("projectState");
  statusBar()->addPermanentWidget(projectLabel_);
  onProjectChanged();
  connect(playback_, &ui::PlaybackController::currentFrameChanged, this, [this](int f, double t) {
    frameLabel_->setSteadyText(
        tr("frame %1 / %2   t = %3 s").arg(f).arg(playback_->frameCount()).arg(t, 0, 'f', 3));
  });
  connect(videoPane_, &ui::VideoPane::pixelHovered, this, [this](QPointF p, QColor c) {
    statusBar()->showMessage(tr("pixel (%1, %2)  rgb %3 %4 %5")
                                 .arg(p.x(), 0, 'f', 1)
                                 .arg(p.y(), 0, 'f', 1)
                                 .arg(c.red())
                                 .arg(c.green())
                                 .arg(c.blue()),
                             2000);
  });
  // The controllers above loaded the user's keys before every menu existed.
  for (const QString& id : actions_->dropMenuMnemonicShortcuts())
    log::warning("shortcut of ", id.toStdString(), " opens a menu: back to its default");
  QSettings settings;
  restoreGeometry(settings.value("window/geometry").toByteArray());
  restoreState(settings.value("window/state").toByteArray());
  statusBar()->showMessage(
      tr("3D view: %1").arg(ui::ViewportWidget::backendName(viewport_->backend())), 5000);
}

MainWindow::~MainWindow() {
  jobs_->cancelAll();
  jobs_->waitForDone();  // workers may still reference the old sequence
}

void MainWindow::createPanes() {
  viewport_ = new ui::ViewportWidget(this);
  setCentralWidget(viewport_);
  auto dock = [this](const QString& title, const QString& name, QWidget* w,
                     Qt::DockWidgetArea area) {
    auto* d = new QDockWidget(title, this);
    d->setObjectName(name);
    d->setWidget(w);
    addDockWidget(area, d);
    return d;
  };
  videoPane_ = new ui::VideoPane(this);
  dock(tr("Video"), "videoDock", videoPane_, Qt::RightDockWidgetArea);
  timeline_ = new ui::TimelineWidget(this);
  dock(tr("Timeline"), "timelineDock", timeline_, Qt::BottomDockWidgetArea);
  inspector_ = new ui::InspectorPanel(this);
  dock(tr("Inspector"), "inspectorDock", inspector_, Qt::LeftDockWidgetArea);
  dock(tr("Layers"), "layersDock", new ui::LayerPanel(this), Qt::LeftDockWidgetArea);
  logPanel_ = new ui::LogPanel(this);
  auto* logDock = dock(tr("Log"), "logDock", logPanel_, Qt::BottomDockWidgetArea);
  tabifyDockWidget(findChild<QDockWidget*>("timelineDock"), logDock);
  findChild<QDockWidget*>("timelineDock")->raise();
}

void MainWindow::createActions() {
  auto* a = actions_;
  connect(a->add("file.open", tr("&Open Sequence..."), tr("File"), QKeySequence::Open),
          &QAction::triggered, this, [this] {
            const QString dir =
                QFileDialog::getExistingDirectory(this, tr("Open a SLOPER4D sequence folder"));
            if (!dir.isEmpty()) openSequence(dir);
          });
  connect(
      a->add("file.demo", tr("Open &Demo Sequence"), tr("File"), QKeySequence(tr("Ctrl+Shift+D"))),
      &QAction::triggered, this, &MainWindow::openDemo);
  connect(a->add("file.quit", tr("&Quit"), tr("File"), QKeySequence::Quit), &QAction::triggered,
          this, &QWidget::close);

  connect(a->add("edit.undo", tr("&Undo"), tr("Edit"), QKeySequence::Undo), &QAction::triggered,
          this, [this] {
            if (project_) project_->undo();
          });
  connect(a->add("edit.redo", tr("&Redo"), tr("Edit"), QKeySequence(tr("Ctrl+Shift+Z"))),
          &QAction::triggered, this, [this] {
            if (project_) project_->redo();
          });
  connect(a->add("review.bookmark", tr("Toggle bookmark at playhead"), tr("Review"),
                 QKeySequence(Qt::Key_B)),
          &QAction::triggered, this, [this] {
            if (!project_)
              return showError(tr("No project"),
                               tr("Open a sequence with a writable project to add bookmarks."));
            try {
              project_->toggleBookmark(playback_->currentFrame(), playback_->currentTime());
            } catch (const std::exception& e) {
              showError(tr("Cannot save the bookmark"), QString::fromUtf8(e.what()));
            }
          });
  connect(a->add("review.nextBookmark", tr("Next bookmark"), tr("Review"), QKeySequence(Qt::Key_N)),
          &QAction::triggered, this, [this] { jumpToBookmark(+1); });
  connect(a->add("review.prevBookmark", tr("Previous bookmark"), tr("Review"),
                 QKeySequence(tr("Shift+N"))),
          &QAction::triggered, this, [this] { jumpToBookmark(-1); });

  auto* pb = playback_;
  connect(a->add("play.toggle", tr("Play / Pause"), tr("Playback"), QKeySequence(Qt::Key_Space)),
          &QAction::triggered, pb, &ui::PlaybackController::togglePlay);
  connect(a->add("play.next", tr("Next frame"), tr("Playback"), QKeySequence(Qt::Key_F)),
          &QAction::triggered, pb, [pb] { pb->step(1); });
  connect(a->add("play.prev", tr("Previous frame"), tr("Playback"), QKeySequence(Qt::Key_D)),
          &QAction::triggered, pb, [pb] { pb->step(-1); });
  a->action("play.next")->setShortcuts({QKeySequence(Qt::Key_F), QKeySequence(Qt::Key_Right)});
  a->action("play.prev")->setShortcuts({QKeySequence(Qt::Key_D), QKeySequence(Qt::Key_Left)});
  connect(
      a->add("play.next10", tr("Forward 10 frames"), tr("Playback"), QKeySequence(tr("Shift+F"))),
      &QAction::triggered, pb, [pb] { pb->step(10); });
  connect(a->add("play.prev10", tr("Back 10 frames"), tr("Playback"), QKeySequence(tr("Shift+D"))),
          &QAction::triggered, pb, [pb] { pb->step(-10); });
  a->action("play.next10")
      ->setShortcuts({QKeySequence(tr("Shift+F")), QKeySequence(tr("Shift+Right"))});
  a->action("play.prev10")
      ->setShortcuts({QKeySequence(tr("Shift+D")), QKeySequence(tr("Shift+Left"))});
  connect(a->add("play.start", tr("First frame"), tr("Playback"), QKeySequence(Qt::Key_Home)),
          &QAction::triggered, pb, &ui::PlaybackController::goToStart);
  connect(a->add("play.end", tr("Last frame"), tr("Playback"), QKeySequence(Qt::Key_End)),
          &QAction::triggered, pb, &ui::PlaybackController::goToEnd);
  connect(a->add("play.goto", tr("Go to frame..."), tr("Playback"), QKeySequence(tr("Ctrl+G"))),
          &QAction::triggered, this, &MainWindow::goToFrameDialog);
  connect(a->add("play.faster", tr("Faster"), tr("Playback"), QKeySequence(Qt::Key_BracketRight)),
          &QAction::triggered, pb, [pb] { pb->setSpeed(pb->speed() * 2); });
  connect(a->add("play.slower", tr("Slower"), tr("Playback"), QKeySequence(Qt::Key_BracketLeft)),
          &QAction::triggered, pb, [pb] { pb->setSpeed(pb->speed() / 2); });

  auto* vp = viewport_;
  connect(a->add("view.reset", tr("Fit to data"), tr("View"), QKeySequence(tr("Ctrl+0"))),
          &QAction::triggered, vp, &ui::ViewportWidget::resetCamera);
  connect(a->add("view.top", tr("Top view"), tr("View"), QKeySequence(tr("Ctrl+1"))),
          &QAction::triggered, vp,
          [vp] { vp->setViewDirection(ui::ViewportWidget::ViewDirection::Top); });
  connect(a->add("view.front", tr("Front view"), tr("View"), QKeySequence(tr("Ctrl+2"))),
          &QAction::triggered, vp,
          [vp] { vp->setViewDirection(ui::ViewportWidget::ViewDirection::Front); });
  connect(a->add("view.side", tr("Side view"), tr("View"), QKeySequence(tr("Ctrl+3"))),
          &QAction::triggered, vp,
          [vp] { vp->setViewDirection(ui::ViewportWidget::ViewDirection::Side); });
  connect(a->add("timeline.all", tr("Show whole timeline"), tr("View"),
                 QKeySequence(tr("Ctrl+Shift+0"))),
          &QAction::triggered, timeline_, &ui::TimelineWidget::showAll);
  connect(
      a->add("jobs.cancel", tr("Cancel running jobs"), tr("Jobs"), QKeySequence(Qt::Key_Escape)),
      &QAction::triggered, jobs_, &JobRunner::cancelAll);
  connect(a->add("help.shortcuts", tr("Keyboard shortcuts"), tr("Help"), QKeySequence(Qt::Key_F1)),
          &QAction::triggered, this, [this] {
            auto* d = new ShortcutsDialog(actions_, this);
            d->setAttribute(Qt::WA_DeleteOnClose);
            d->open();
          });
  a->action("help.shortcuts")
      ->setShortcuts({QKeySequence(Qt::Key_F1), QKeySequence(Qt::Key_Question)});
  connect(a->add("help.about", tr("About"), tr("Help")), &QAction::triggered, this, [this] {
    QMessageBox::about(
        this, tr("About SLOPER4D Studio"),
        tr("SLOPER4D Studio %1\nAnnotation and review of scene-aware 4D human capture.")
            .arg(S4D_VERSION_STRING));
  });
}

void MainWindow::createMenus() {
  auto* a = actions_;
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->setObjectName("fileMenu");
  file->addAction(a->action("file.open"));
  recentMenu_ = file->addMenu(tr("Open &Recent"));
  rebuildRecentMenu();
  file->addAction(a->action("file.demo"));
  file->addSeparator();
  QMenu* importMenu = file->addMenu(tr("&Import"));  // filled by plugins
  QMenu* exportMenu = file->addMenu(tr("&Export"));
  file->addSeparator();
  file->addAction(a->action("file.quit"));
  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  edit->addAction(a->action("edit.undo"));
  edit->addAction(a->action("edit.redo"));
  QMenu* review = menuBar()->addMenu(tr("&Review"));
  review->setObjectName("reviewMenu");
  for (const char* id : {"review.bookmark", "review.prevBookmark", "review.nextBookmark"})
    review->addAction(a->action(id));
  QMenu* play = menuBar()->addMenu(tr("&Playback"));
  for (const char* id : {"play.toggle", "play.prev", "play.next", "play.prev10", "play.next10",
                         "play.start", "play.end", "play.goto", "play.slower", "play.faster"})
    play->addAction(a->action(id));
  QMenu* view = menuBar()->addMenu(tr("&View"));
  view->setObjectName("viewMenu");
  for (const char* id : {"view.reset", "view.top", "view.front", "view.side", "timeline.all"})
    view->addAction(a->action(id));
  view->addSeparator();
  for (QDockWidget* d : findChildren<QDockWidget*>()) view->addAction(d->toggleViewAction());
  QMenu* jobs = menuBar()->addMenu(tr("&Jobs"));
  jobs->addAction(a->action("jobs.cancel"));
  auto* plugins =
      new PluginController(this, {menuBar()->addMenu(tr("P&lugins")), importMenu, exportMenu});
  connect(plugins, &PluginController::sequenceFilesChanged, this, &MainWindow::openSequence);
  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(a->action("help.shortcuts"));
  help->addAction(a->action("help.about"));
}

void MainWindow::openSequence(const QString& folder) {
  statusBar()->showMessage(tr("Opening %1 ...").arg(folder));
  struct Opened {
    std::shared_ptr<Sequence> sequence;
    std::shared_ptr<VideoFrameSource> video;
    QString videoProblem;
    std::unique_ptr<ProjectSession> project;
    QString projectProblem;
  };
  auto result = std::make_shared<Opened>();
  const std::filesystem::path path = folder.toStdString();
  const std::filesystem::path projectOverride = projectOverride_.toStdString();
  QThread* guiThread = thread();
  // Release the previous project first: its lock must not block reopening the same sequence.
  setProject(nullptr, {});
  jobs_->submit(
      tr("Opening %1").arg(folder),
      [result, path, projectOverride, guiThread](JobContext& job) {
        SubJobContext seqJob(job, 0.0, 0.6);
        SequenceOpenOptions options;
        options.summarizeVideo = false;  // indexed once, below, by the frame source
        result->sequence = Sequence::open(path, options, &seqJob);
        job.reportProgress(0.6, "opening the project");
        try {
          result->project = ProjectSession::open(
              projectOverride.empty() ? result->sequence->layout().defaultProjectFile()
                                      : projectOverride);
          result->project->moveToThread(guiThread);
        } catch (const std::exception& e) {
          result->projectProblem = QString::fromUtf8(e.what());
        }
        const auto& video = result->sequence->layout().video;
        if (!video.empty()) {
          job.reportProgress(0.7, "indexing video");
          try {
            result->video = std::make_shared<VideoFrameSource>(video);
          } catch (const std::exception& e) {
            result->videoProblem = QString::fromUtf8(e.what());
          }
        }
      },
      [this, result, folder] {
        sequenceView_->setSequence(result->sequence, result->video, result->videoProblem);
        reviewPanes_->setSequence(result->sequence);
        setProject(std::move(result->project), result->projectProblem);
        inspector_->setSection(tr("Sequence"), {});
        ui::InspectorPanel::Rows rows;
        for (const auto& summary : result->sequence->summaries()) {
          StreamSummary s = summary;
          if (s.name == "video" && result->video)
            s.count = static_cast<std::size_t>(result->video->info().frameCount);
          if (s.name == "video" && !result->videoProblem.isEmpty())
            s.problems.push_back(result->videoProblem.toStdString());
          rows.emplace_back(QString::fromStdString(s.name),
                            s.present ? (s.count ? tr("%1 items").arg(s.count) : tr("present")) +
                                            (s.problems.empty() ? QString()
                                             : s.problems.size() == 1
                                                 ? tr(" (1 problem)")
                                                 : tr(" (%1 problems)").arg(s.problems.size()))
                                      : tr("missing"));
        }
        inspector_->setSection(tr("Sequence"), rows);
        setWindowTitle(
            tr("%1 - SLOPER4D Studio").arg(QString::fromStdString(result->sequence->name())));
        rememberRecent(folder);
        statusBar()->showMessage(tr("Opened %1").arg(folder), 5000);
        emit sequenceOpened(folder);
      },
      [this, folder](const QString& message, bool cancelled) {
        if (!cancelled) showError(tr("Cannot open sequence"), message);
        emit sequenceFailed(message);
      });
}

void MainWindow::openDemo() {
  const QString dir = QString::fromStdString(demoSequenceDir().string());
  if (demoSequenceReady(demoSequenceDir())) {
    openSequence(dir);
    return;
  }
  jobs_->submit(
      tr("Generating the demo sequence"),
      [](JobContext& job) { generateDemoSequence(demoSequenceDir(), job); },
      [this, dir] { openSequence(dir); },
      [this](const QString& message, bool cancelled) {
        if (!cancelled) showError(tr("Cannot generate the demo"), message);
        emit sequenceFailed(message);
      });
}

void MainWindow::setProject(std::unique_ptr<ProjectSession> project, const QString& problem) {
  project_ = std::move(project);
  if (project_)
    connect(project_.get(), &ProjectSession::changed, this, &MainWindow::onProjectChanged);
  reviewPanes_->setProject(project_.get());
  if (!problem.isEmpty())
    showError(
        tr("The project cannot be opened"),
        tr("%1\n\nThe sequence is open for viewing; edits are disabled so nothing can be lost.")
            .arg(problem));
  onProjectChanged();
}

void MainWindow::onProjectChanged() {
  QAction* undo = actions_->action("edit.undo");
  QAction* redo = actions_->action("edit.redo");
  const bool can = project_ != nullptr;
  undo->setEnabled(can && project_->undoStack().canUndo());
  redo->setEnabled(can && project_->undoStack().canRedo());
  undo->setText(undo->isEnabled()
                    ? tr("&Undo %1").arg(QString::fromStdString(project_->undoStack().undoText()))
                    : tr("&Undo"));
  redo->setText(redo->isEnabled()
                    ? tr("&Redo %1").arg(QString::fromStdString(project_->undoStack().redoText()))
                    : tr("&Redo"));
  actions_->action("review.bookmark")->setEnabled(can);
  if (!can) {
    projectLabel_->setText(tr("no project (read only)"));
    sequenceView_->setBookmarks({});
    return;
  }
  // Every edit is written through when it is made: the project is always saved.
  projectLabel_->setText(tr("project %1: %2 edits, all saved")
                             .arg(QString::fromStdString(project_->file().filename().string()))
                             .arg(project_->undoStack().index()));
  std::vector<double> times;
  const auto& frameTimes = playback_->frameTimes();
  for (int f : project_->bookmarkFrames())
    if (f >= 0 && f < static_cast<int>(frameTimes.size()))
      times.push_back(frameTimes[static_cast<std::size_t>(f)]);
  sequenceView_->setBookmarks(std::move(times));
}

void MainWindow::jumpToBookmark(int direction) {
  if (!project_) return;
  const auto frames = project_->bookmarkFrames();
  const int cur = playback_->currentFrame();
  if (direction > 0) {
    for (int f : frames)
      if (f > cur) return playback_->setCurrentFrame(f);
  } else {
    for (auto it = frames.rbegin(); it != frames.rend(); ++it)
      if (*it < cur) return playback_->setCurrentFrame(*it);
  }
}

void MainWindow::showError(const QString& title, const QString& message) {
  statusBar()->showMessage(message, 10000);
  // Window-modal and non-blocking: the GUI keeps running (and tests can close it).
  auto* box = new QMessageBox(QMessageBox::Warning, title, message, QMessageBox::Ok, this);
  box->setObjectName("errorBox");
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->open();
}

void MainWindow::rememberRecent(const QString& folder) {
  QSettings settings;
  QStringList recent = settings.value("recentSequences").toStringList();
  recent.removeAll(folder);
  recent.prepend(folder);
  while (recent.size() > 10) recent.removeLast();
  settings.setValue("recentSequences", recent);
  rebuildRecentMenu();
}

void MainWindow::rebuildRecentMenu() {
  recentMenu_->clear();
  const QStringList recent = QSettings().value("recentSequences").toStringList();
  for (const QString& f : recent) recentMenu_->addAction(f, this, [this, f] { openSequence(f); });
  recentMenu_->setEnabled(!recent.isEmpty());
}

void MainWindow::goToFrameDialog() {
  bool ok = false;
  const int n = std::max(1, playback_->frameCount());
  const int f = QInputDialog::getInt(this, tr("Go to frame"), tr("Frame (0 to %1):").arg(n - 1),
                                     playback_->currentFrame(), 0, n - 1, 1, &ok);
  if (ok) playback_->setCurrentFrame(f);
}

void MainWindow::closeEvent(QCloseEvent* event) {
  QSettings settings;
  settings.setValue("window/geometry", saveGeometry());
  settings.setValue("window/state", saveState());
  jobs_->cancelAll();
  event->accept();
}

}  // namespace s4d::app
