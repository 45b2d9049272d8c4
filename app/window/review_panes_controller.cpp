#include "app/window/review_panes_controller.h"

#include <QAction>
#include <QDockWidget>
#include <QMainWindow>
#include <QMenu>
#include <QMenuBar>

#include "app/jobs/job_runner.h"
#include "app/project/project_session.h"
#include "app/window/action_registry.h"
#include "app/window/scene_layers_controller.h"
#include "app/window/sequence_view_controller.h"
#include "core/base/log.h"
#include "core/calib/stored_calibration.h"
#include "core/export/export_inputs.h"
#include "core/pipeline/accepted_fit_motion.h"
#include "core/sequence/sequence.h"
#include "widgets/common/latest_request_worker.h"
#include "widgets/panels/plot_panel.h"
#include "widgets/timeline/playback_controller.h"
#include "widgets/timeline/timeline_widget.h"
#include "widgets/video/video_pane.h"

namespace s4d::app {

ReviewPanesController::ReviewPanesController(QMainWindow* window, ActionRegistry* actions,
                                             JobRunner* jobs, SequenceViewController* view,
                                             const StudioPanes& panes)
    : QObject(window),
      actions_(actions),
      jobs_(jobs),
      view_(view),
      panes_(std::make_unique<StudioPanes>(panes)),
      worker_(std::make_unique<ui::LatestRequestWorker>()) {
  plots_ = new ui::PlotPanel(window);
  auto* dock = new QDockWidget(tr("Plots"), window);
  dock->setObjectName("plotDock");
  dock->setWidget(plots_);
  window->addDockWidget(Qt::RightDockWidgetArea, dock);
  createActions(window);
  // The accepted fits need the scene layers' IMU rows: refresh once those are loaded.
  connect(view_->sceneLayers(), &SceneLayersController::dataLoaded, this,
          &ReviewPanesController::refreshAcceptedFit);
  auto* pb = panes_->playback;
  connect(pb, &ui::PlaybackController::currentFrameChanged, this,
          &ReviewPanesController::onFrameChanged);
  connect(panes_->timeline, &ui::TimelineWidget::visibleRangeChanged, plots_,
          &ui::PlotPanel::setTimeRange);
  connect(plots_, &ui::PlotPanel::scrubbed, pb, &ui::PlaybackController::seekTime);
  // The playhead's overlay is a piece of its frame: the window composes once it is in.
  view_->addFramePiece([self = QPointer<ReviewPanesController>(this)] {
    return self && self->sequence_ && self->extras_ && self->shownSerial_ != self->requestSerial_;
  });
}

ReviewPanesController::~ReviewPanesController() {
  worker_.reset();
}

void ReviewPanesController::createActions(QMainWindow* window) {
  QMenu* menu = window->menuBar()->addMenu(tr("&Overlays"));
  struct Toggle {
    const char* id;
    QString text;
    const char* key;
    bool overlay::OverlayLayers::*member;
  };
  const Toggle toggles[] = {
      {"overlay.boxes", tr("2D boxes and track IDs"), "Alt+1", &overlay::OverlayLayers::boxes},
      {"overlay.skeletons", tr("COCO-17 skeletons"), "Alt+2", &overlay::OverlayLayers::skeletons},
      {"overlay.lidar", tr("LiDAR points (colour by depth)"), "Alt+3",
       &overlay::OverlayLayers::lidarPoints},
      {"overlay.mesh", tr("SMPL mesh"), "Alt+4", &overlay::OverlayLayers::mesh},
      {"overlay.meshFilled", tr("Filled mesh (else wireframe)"), "Alt+5",
       &overlay::OverlayLayers::meshFilled},
      {"overlay.performerPoints", tr("Performer's points"), "Alt+6",
       &overlay::OverlayLayers::performerPoints},
  };
  for (const Toggle& t : toggles) {
    QAction* a =
        actions_->add(t.id, t.text, tr("Overlays"), QKeySequence(QString::fromLatin1(t.key)));
    a->setCheckable(true);
    a->setChecked(layers_.*t.member);
    auto member = t.member;
    connect(a, &QAction::toggled, this, [this, member](bool on) {
      overlay::OverlayLayers l = layers_;
      l.*member = on;
      setLayers(l);
    });
    menu->addAction(a);
  }
  menu->addSeparator();
  auto* tl = panes_->timeline;
  auto* pb = panes_->playback;
  connect(actions_->add("timeline.nextItem", tr("Next item on the selected lane"), tr("Timeline"),
                        QKeySequence(Qt::Key_Period)),
          &QAction::triggered, this, [this] { jumpToItem(+1); });
  connect(actions_->add("timeline.prevItem", tr("Previous item on the selected lane"),
                        tr("Timeline"), QKeySequence(Qt::Key_Comma)),
          &QAction::triggered, this, [this] { jumpToItem(-1); });
  connect(actions_->add("timeline.nextLane", tr("Select the lane below"), tr("Timeline"),
                        QKeySequence(tr("Alt+Down"))),
          &QAction::triggered, tl, [tl] { tl->setSelectedLane(tl->selectedLane() + 1); });
  connect(actions_->add("timeline.prevLane", tr("Select the lane above"), tr("Timeline"),
                        QKeySequence(tr("Alt+Up"))),
          &QAction::triggered, tl, [tl] { tl->setSelectedLane(tl->selectedLane() - 1); });
  auto updateLoop = [tl, pb](int first, int last) {
    pb->setLoopRange(first, last);
    const auto& t = pb->frameTimes();
    if (first <= last && last < static_cast<int>(t.size()))
      tl->setLoopRange(t[static_cast<std::size_t>(first)], t[static_cast<std::size_t>(last)]);
    else
      tl->setLoopRange(0, -1);
  };
  // The loop's ends live in the playback controller; remember them here to edit one end.
  auto loopEnds = std::make_shared<std::pair<int, int>>(0, -1);
  connect(actions_->add("play.loopIn", tr("Loop from the playhead"), tr("Playback"),
                        QKeySequence(Qt::Key_I)),
          &QAction::triggered, this, [pb, loopEnds, updateLoop] {
            loopEnds->first = pb->currentFrame();
            if (loopEnds->second < loopEnds->first) loopEnds->second = pb->frameCount() - 1;
            updateLoop(loopEnds->first, loopEnds->second);
          });
  connect(actions_->add("play.loopOut", tr("Loop to the playhead"), tr("Playback"),
                        QKeySequence(Qt::Key_O)),
          &QAction::triggered, this, [pb, loopEnds, updateLoop] {
            loopEnds->second = pb->currentFrame();
            if (loopEnds->first > loopEnds->second) loopEnds->first = 0;
            updateLoop(loopEnds->first, loopEnds->second);
          });
  connect(actions_->add("play.loopClear", tr("Clear the loop"), tr("Playback"),
                        QKeySequence(tr("Shift+L"))),
          &QAction::triggered, this, [loopEnds, updateLoop] {
            *loopEnds = {0, -1};
            updateLoop(0, -1);
          });
  for (const char* id : {"timeline.prevItem", "timeline.nextItem", "timeline.prevLane",
                         "timeline.nextLane", "play.loopIn", "play.loopOut", "play.loopClear"})
    menu->addAction(actions_->action(id));
  menu->addSeparator();
  if (auto* dock = window->findChild<QDockWidget*>("plotDock"))
    menu->addAction(dock->toggleViewAction());
  actions_->loadUserShortcuts();  // the user's keys for the actions added here
}

void ReviewPanesController::setLayers(const overlay::OverlayLayers& layers) {
  layers_ = layers;
  requestOverlay();
}

void ReviewPanesController::setTrackBoxes(std::shared_ptr<const overlay::TrackBoxes> boxes) {
  if (!boxes && !trackBoxes_) return;
  trackBoxes_ = std::move(boxes);
  requestOverlay();
}

void ReviewPanesController::setSequence(std::shared_ptr<const Sequence> sequence) {
  if (extrasJob_) jobs_->cancel(extrasJob_);
  worker_->setHandler({});
  sequence_ = std::move(sequence);
  extras_.reset();
  camera_.reset();
  lidarToCamera_ = Eigen::Matrix4d::Identity();
  acceptedFitSignature_.clear();
  trackBoxes_.reset();  // the track editor sets the new project's
  shownVideoFrame_ = shownLidarFrame_ = -1;
  shownSerial_ = requestSerial_;  // nothing on its way until the extras are in
  panes_->video->setOverlay(nullptr);
  plots_->clear();
  if (!sequence_) return;
  plots_->setTimeRange(panes_->timeline->visibleBegin(), panes_->timeline->visibleEnd());
  auto result = std::make_shared<std::shared_ptr<const pipeline::SequenceExtras>>();
  auto seq = sequence_;
  extrasJob_ = jobs_->submit(
      tr("Reading overlays and plots"),
      [result, seq](JobContext& job) {
        *result =
            std::make_shared<pipeline::SequenceExtras>(pipeline::loadSequenceExtras(*seq, job));
      },
      [this, result, seq] {
        if (seq == sequence_) onExtras(*result);
      },
      [](const QString&, bool) {});
}

void ReviewPanesController::onExtras(std::shared_ptr<const pipeline::SequenceExtras> extras) {
  extrasJob_ = 0;
  extras_ = std::move(extras);
  const Sequence* seq = sequence_.get();
  auto inputs = extras_->overlay;
  worker_->setHandler([this, seq, inputs](int serial) {
    Pending p;
    {
      std::lock_guard lock(pendingMutex_);
      p = pending_;
    }
    std::shared_ptr<const PointCloud> cloud;
    if (p.layers.lidarPoints && p.lidarFrame >= 0 &&
        p.lidarFrame < static_cast<int>(seq->lidarFrameCount())) {
      try {
        cloud = seq->lidarFrame(
            static_cast<std::size_t>(p.lidarFrame));  // cached: shared with the 3D view
      } catch (const std::exception&) {
      }
    }
    auto out = std::make_shared<overlay::FrameOverlay>();
    if (inputs) {
      overlay::OverlayRequest r;
      r.videoFrame = p.videoFrame;
      r.lidarFrame = p.lidarFrame;
      r.lidarCloud = cloud.get();
      r.layers = p.layers;
      r.camera = p.camera;
      r.lidarToCamera = p.lidarToCamera;
      r.trackBoxes = p.trackBoxes.get();
      *out = overlay::buildFrameOverlay(*inputs, r);
    }
    QMetaObject::invokeMethod(
        this,
        [this, out, serial] {
          if (serial != requestSerial_) return;  // the playhead moved on
          shownSerial_ = serial;
          shownVideoFrame_ = out->videoFrame;
          shownLidarFrame_ = out->lidarFrame;
          panes_->video->setOverlay(out);
          emit overlayShown(out->videoFrame, out->lidarFrame);
          view_->framePieceArrived();
        },
        Qt::QueuedConnection);
  });
  refreshClocksAndLanes();
  requestOverlay();
  emit extrasLoaded();
}

void ReviewPanesController::setProject(ProjectSession* project) {
  if (project_) disconnect(project_, nullptr, this, nullptr);
  project_ = project;
  if (project_)
    connect(project_, &ProjectSession::changed, this,
            &ReviewPanesController::refreshClocksAndLanes);
  refreshClocksAndLanes();
}

void ReviewPanesController::refreshClocksAndLanes() {
  if (!sequence_ || !extras_) return;
  pipeline::StreamClocks clocks = extras_->defaultClocks;
  ProjectLaneData lanes;
  if (project_) {
    try {
      pipeline::applyProjectClocks(project_->store(), clocks);
      lanes = readProjectLaneData(project_->store(), clocks);
    } catch (const std::exception& e) {
      // An unreadable project entry must not take the lanes down: the defaults stay.
      log::warning("the timeline keeps the default clocks: ", e.what());
    }
  }
  view_->setLaneExtras(extras_->imuFrames, extras_->imuRate, extras_->overlay, std::move(lanes));
  view_->setStreamClocks(clocks);
  fillPlots();  // the 100 Hz foot heights follow the IMU clock
  refreshCalibration();
  refreshAcceptedFit();
}

void ReviewPanesController::refreshCalibration() {
  std::optional<CameraIntrinsics> camera =
      extras_->overlay ? extras_->overlay->camera : std::nullopt;
  Eigen::Matrix4d lidarToCamera = Eigen::Matrix4d::Identity();
  if (extras_->overlay) lidarToCamera = extras_->overlay->lidarToCamera;
  if (project_) {
    try {
      calib::applyStoredCalibration(project_->store(), camera, lidarToCamera);
    } catch (const std::exception& e) {
      log::warning("overlays keep the dataset's calibration: ", e.what());
    }
  }
  const bool changed = camera.has_value() != camera_.has_value() ||
                       (camera && !(camera->fx == camera_->fx && camera->fy == camera_->fy &&
                                    camera->cx == camera_->cx && camera->cy == camera_->cy &&
                                    camera->dist == camera_->dist)) ||
                       lidarToCamera != lidarToCamera_;
  camera_ = camera;
  lidarToCamera_ = lidarToCamera;
  // The 3D view's frustum uses the same calibration as the overlays.
  view_->sceneLayers()->setCalibration(camera_, lidarToCamera_);
  if (changed) requestOverlay();
}

void ReviewPanesController::refreshAcceptedFit() {
  if (fittedBodyOwner_) return;  // the owner shows the accepted fits with its preview
  SceneLayersController* layers = view_->sceneLayers();
  const pipeline::SceneLayerData* data = layers->data();
  if (!data || !project_) {
    acceptedFitSignature_.clear();
    if (layers->hasAcceptedFit()) layers->setAcceptedFitMotion(nullptr);
    return;
  }
  try {
    const std::string signature = pipeline::acceptedFitSignature(project_->store());
    if (signature == acceptedFitSignature_ && !signature.empty()) return;
    acceptedFitSignature_ = signature;
    layers->setAcceptedFitMotion(std::make_shared<const pipeline::FrameMotion>(
        pipeline::acceptedFitMotion(*data, project_->store())));
  } catch (const std::exception& e) {
    log::warning("no fitted (accepted) body: ", e.what());
    layers->setAcceptedFitMotion(nullptr);
  }
}

void ReviewPanesController::fillPlots() {
  // Replaced by id, not cleared: evaluation curves on the same panel stay.
  if (!extras_) return;
  if (!extras_->imuLeftFoot.times.empty()) {
    // The mocap npz at its own rate, placed on master time by the IMU clock model.
    const auto& clock = view_->streamClocks().imu.model;
    auto toMaster = [&clock](const std::vector<double>& t) {
      std::vector<double> m(t.size());
      for (std::size_t i = 0; i < t.size(); ++i) m[i] = clock.toMaster(t[i]);
      return m;
    };
    plots_->setPlot(
        ui::Plot{"imu.feet",
                 tr("IMU feet (m)"),
                 {{tr("left"), QColor(120, 200, 255), toMaster(extras_->imuLeftFoot.times),
                   extras_->imuLeftFoot.values},
                  {tr("right"), QColor(255, 160, 90), toMaster(extras_->imuRightFoot.times),
                   extras_->imuRightFoot.values}}});
  } else if (!extras_->leftFoot.times.empty()) {
    plots_->setPlot(ui::Plot{
        "imu.feet",
        tr("IMU feet (m)"),
        {{tr("left"), QColor(120, 200, 255), extras_->leftFoot.times, extras_->leftFoot.values},
         {tr("right"), QColor(255, 160, 90), extras_->rightFoot.times,
          extras_->rightFoot.values}}});
  }
  if (!extras_->performerPoints.times.empty())
    plots_->setPlot(ui::Plot{"performer.points",
                             tr("performer points"),
                             {{tr("points"), QColor(255, 80, 200), extras_->performerPoints.times,
                               extras_->performerPoints.values}}});
  plots_->setTimeRange(panes_->timeline->visibleBegin(), panes_->timeline->visibleEnd());
  plots_->setPlayheadTime(panes_->playback->currentTime());
}

void ReviewPanesController::onFrameChanged(int, double time) {
  plots_->setPlayheadTime(time);
  requestOverlay();
}

void ReviewPanesController::requestOverlay() {
  if (!sequence_ || !extras_) return;
  {
    std::lock_guard lock(pendingMutex_);
    pending_.lidarFrame = panes_->playback->currentFrame();
    pending_.videoFrame = view_->videoFrameForTime(panes_->playback->currentTime());
    pending_.layers = layers_;
    pending_.camera = camera_;
    pending_.lidarToCamera = lidarToCamera_;
    pending_.trackBoxes = trackBoxes_;
  }
  worker_->request(++requestSerial_);
}

void ReviewPanesController::jumpToItem(int direction) {
  auto* tl = panes_->timeline;
  auto* pb = panes_->playback;
  double t = pb->currentTime();
  // An item less than half a frame away would snap back to this frame: skip to the next.
  for (int guard = 0; guard < 1000; ++guard) {
    const auto next = tl->adjacentItemTime(tl->selectedLane(), t, direction);
    if (!next) return;
    const int frame = pb->frameNearest(*next);
    if (frame != pb->currentFrame()) return pb->setCurrentFrame(frame);
    t = *next;
  }
}

void ReviewPanesController::waitForOverlayIdle() {
  worker_->waitIdle();
}

}  // namespace s4d::app
