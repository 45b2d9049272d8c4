#include "app/window/calibration_controller.h"

#include <QAction>
#include <QDockWidget>
#include <QMenu>
#include <QMenuBar>
#include <QSignalBlocker>
#include <QStatusBar>
#include <cmath>
#include <functional>
#include <vector>

#include "app/jobs/job_runner.h"
#include "app/project/project_session.h"
#include "app/window/action_registry.h"
#include "app/window/main_window.h"
#include "app/window/review_panes_controller.h"
#include "app/window/scene_layers_controller.h"
#include "app/window/sequence_view_controller.h"
#include "core/pipeline/scene_layer_data.h"
#include "core/pointcloud/scene_lod.h"
#include "core/points/ground_plane.h"
#include "core/project/command.h"
#include "core/sequence/sequence.h"
#include "widgets/panels/calibration_panel.h"
#include "widgets/timeline/playback_controller.h"
#include "widgets/video/pair_marker_overlay.h"
#include "widgets/video/video_pane.h"

namespace s4d::app {
namespace {

QString tr(const char* text) {
  return QObject::tr(text);
}

// The ground fit's input: the scene map level nearest 0.1 m voxels (enough points for a
// plane, few enough to copy), else the LiDAR frame at the playhead.
std::shared_ptr<const PointCloud> groundCloud(const pipeline::SceneLayerData* data,
                                              const Sequence& seq, int frame, QString& source) {
  if (data && data->sceneLod && !data->sceneLod->levels.empty()) {
    const auto& levels = data->sceneLod->levels;
    std::size_t best = 0;
    for (std::size_t i = 0; i < levels.size(); ++i)
      if (std::abs(levels[i].voxelSize - 0.1f) < std::abs(levels[best].voxelSize - 0.1f)) best = i;
    source = tr("scene map (%1 m voxels)").arg(levels[best].voxelSize);
    // Aliasing the level keeps the whole LOD alive while the worker reads it.
    return std::shared_ptr<const PointCloud>(data->sceneLod, &levels[best].cloud);
  }
  if (frame >= 0 && frame < static_cast<int>(seq.lidarFrameCount()) &&
      seq.hasLidarFrame(static_cast<std::size_t>(frame))) {
    source = tr("LiDAR frame %1 (no scene map)").arg(frame);
    return seq.lidarFrame(static_cast<std::size_t>(frame));
  }
  return nullptr;
}

}  // namespace

CalibrationController::CalibrationController(MainWindow* window)
    : QObject(window), window_(window) {
  setObjectName("calibrationController");
  panel_ = new ui::CalibrationPanel(window);
  markers_ = new ui::PairMarkerOverlay(window->videoPane());
  auto* dock = new QDockWidget(tr("Calibration"), window);
  dock->setObjectName("calibrationDock");
  dock->setWidget(panel_);
  window->addDockWidget(Qt::RightDockWidgetArea, dock);

  struct Spec {
    const char* id;
    QString text;
    const char* key;
    std::function<void()> run;
  };
  const std::vector<Spec> specs = {
      {"calib.pick", tr("Pick 2D-3D pairs (video pixel + 3D point)"), "Ctrl+K", {}},
      {"calib.solve", tr("Solve the camera extrinsics (PnP)"), "Ctrl+Shift+K", [this] { solve(); }},
      {"calib.repick", tr("Re-pick the selected pair"), "Alt+K",
       [this] { startRepick(panel_->selectedKey()); }},
      {"calib.delete", tr("Delete the selected pair"), "Ctrl+Del",
       [this] { deletePair(panel_->selectedKey()); }},
      {"calib.ground", tr("Fit the ground plane of the scene map"), "Ctrl+Shift+G",
       [this] { fitGround(); }},
      {"calib.imu", tr("Align the IMU to the world (R_WI)"), "Ctrl+Shift+W",
       [this] { alignImu(); }},
  };
  ActionRegistry* a = window->actions();
  QMenuBar* bar = window->menuBar();
  auto* menu = new QMenu(tr("&Calibration"), bar);
  menu->setObjectName("calibrationMenu");
  QAction* help = nullptr;  // before Help
  for (QAction* m : bar->actions())
    if (m->text().contains(tr("Help"))) help = m;
  if (help)
    bar->insertMenu(help, menu);
  else
    bar->addMenu(menu);
  for (const Spec& s : specs) {
    QAction* action =
        a->add(s.id, s.text, tr("Calibration"), QKeySequence(QString::fromLatin1(s.key)));
    if (s.run) connect(action, &QAction::triggered, this, s.run);
    menu->addAction(action);
  }
  QAction* pick = a->action("calib.pick");
  pick->setCheckable(true);
  connect(pick, &QAction::toggled, this, &CalibrationController::setPickMode);
  menu->addSeparator();
  menu->addAction(dock->toggleViewAction());
  if (auto* view = window->findChild<QMenu*>("viewMenu")) view->addAction(dock->toggleViewAction());

  connect(panel_, &ui::CalibrationPanel::pickModeToggled, this,
          &CalibrationController::setPickMode);
  connect(panel_, &ui::CalibrationPanel::solveRequested, this, [this] { solve(); });
  connect(panel_, &ui::CalibrationPanel::deleteRequested, this,
          [this](const QString& key) { deletePair(key); });
  connect(panel_, &ui::CalibrationPanel::repickRequested, this,
          [this](const QString& key) { startRepick(key); });
  connect(panel_, &ui::CalibrationPanel::groundRequested, this, [this] { fitGround(); });
  connect(panel_, &ui::CalibrationPanel::groundHeightEdited, this,
          [this](double h) { setGroundHeight(h); });
  connect(panel_, &ui::CalibrationPanel::imuRequested, this, [this] { alignImu(); });
  connect(panel_, &ui::CalibrationPanel::selectionChanged, this, [this] { updateMarkers(); });
  connect(window->videoPane(), &ui::VideoPane::pixelPicked, this,
          &CalibrationController::onPixelPicked);
  connect(window->sequenceView()->sceneLayers(), &SceneLayersController::pointPicked, this,
          &CalibrationController::onPointPicked);
  connect(window, &MainWindow::sequenceOpened, this, &CalibrationController::onSequenceOpened);
  a->loadUserShortcuts();
  setStatus(tr("Open a sequence to calibrate its camera."));
  updateHint();
}

CalibrationController::~CalibrationController() {
  if (groundJob_) window_->jobs()->cancel(groundJob_);
}

void CalibrationController::onSequenceOpened() {
  if (groundJob_) window_->jobs()->cancel(groundJob_);
  groundJob_ = 0;
  panel_->setBusy(false);
  lastSolve_.reset();
  solvedValues_.clear();
  repickKey_.clear();
  clearPending();
  if (session_.bind(window_->project(), this, &CalibrationController::refresh)) {
    setStatus(
        tr("Ctrl+K: pick pairs (a video pixel and its 3D point), then Ctrl+Shift+K to "
           "solve."));
  } else {
    setStatus(tr("No writable project: calibration edits are disabled."));
  }
  refresh();
}

bool CalibrationController::ready(const QString& what) {
  // The window drops its project before opening another sequence: never use a stale store.
  if (session_.belongsTo(window_->project()) && window_->sequenceView()->sequence()) return true;
  fail(tr("Cannot %1: open a sequence with a writable project first.").arg(what));
  return false;
}

void CalibrationController::setStatus(const QString& text) {
  panel_->setStatus(text);
}

void CalibrationController::fail(const QString& text) {
  setStatus(text);
  window_->statusBar()->showMessage(text, 8000);
}

void CalibrationController::setPickMode(bool on) {
  pickMode_ = on;
  panel_->setPickMode(on);
  if (QAction* a = window_->actions()->action("calib.pick"); a && a->isChecked() != on) {
    const QSignalBlocker block(a);
    a->setChecked(on);
  }
  if (!on) {
    clearPending();
    repickKey_.clear();
    refresh();
  }
  updateHint();
}

void CalibrationController::clearPending() {
  pendingPixel_.reset();
  pendingPoint_.reset();
  pendingLayer_.clear();
}

void CalibrationController::updateHint() {
  QString hint;
  if (!pickMode_) {
    hint = tr("Pick mode is off (Ctrl+K).");
  } else if (pendingPixel_) {
    hint = tr("Pixel (%1, %2) on video frame %3: now click its point in the 3D view.")
               .arg(pendingPixel_->pixel.x(), 0, 'f', 1)
               .arg(pendingPixel_->pixel.y(), 0, 'f', 1)
               .arg(pendingPixel_->videoFrame);
  } else if (pendingPoint_) {
    hint = tr("Point (%1, %2, %3) of the %4: now click its pixel in the video.")
               .arg(pendingPoint_->x(), 0, 'f', 2)
               .arg(pendingPoint_->y(), 0, 'f', 2)
               .arg(pendingPoint_->z(), 0, 'f', 2)
               .arg(pendingLayer_);
  } else {
    hint = tr("Click a pixel in the video or a point in the 3D view.");
  }
  if (pickMode_ && !repickKey_.isEmpty()) hint = tr("Re-picking pair %1. ").arg(repickKey_) + hint;
  panel_->setPickHint(hint);
  updateMarkers();
}

void CalibrationController::updateMarkers() {
  if (pendingPixel_)
    markers_->setPending(QPointF(pendingPixel_->pixel.x(), pendingPixel_->pixel.y()),
                         pendingPixel_->videoFrame);
  else
    markers_->setPending(std::nullopt, -1);
  std::vector<ui::PairMarker> out;
  if (session_) {
    const QString selected = panel_->selectedKey();
    for (const calib::CalibPair& p : session_->pairs()) {
      ui::PairMarker m;
      m.pixel = QPointF(p.pixel.x(), p.pixel.y());
      m.videoFrame = p.videoFrame;
      m.label = QString::fromStdString(p.key);
      m.selected = m.label == selected;
      const auto solved = solvedValues_.find(p.key);
      if (lastSolve_ && solved != solvedValues_.end() &&
          solved->second == calib::pairValueJson(p)) {
        if (const calib::PnpResidual* r = lastSolve_->residualOf(p.key)) {
          m.outlier = r->outlier;
          if (std::isfinite(r->errorPx)) m.projected = QPointF(r->projected.x(), r->projected.y());
        }
      }
      out.push_back(std::move(m));
    }
  }
  markers_->setMarkers(std::move(out));
}

void CalibrationController::onPixelPicked(double u, double v) {
  if (!pickMode_ || !ready(tr("pick a pair"))) return;
  PendingPixel p;
  p.pixel = Eigen::Vector2d(u, v);
  p.videoFrame = window_->videoPane()->frameIndex();
  if (p.videoFrame < 0)
    p.videoFrame = window_->sequenceView()->videoFrameForTime(window_->playback()->currentTime());
  p.lidarFrame = window_->playback()->currentFrame();
  if (p.videoFrame < 0 || p.lidarFrame < 0) return fail(tr("No video frame is shown to pick on."));
  pendingPixel_ = p;
  if (pendingPoint_) return completePair();
  updateHint();
}

void CalibrationController::onPointPicked(const QVector3D& point, const QString& layer) {
  if (!pickMode_ || !ready(tr("pick a pair"))) return;
  pendingPoint_ = Eigen::Vector3d(point.x(), point.y(), point.z());
  pendingLayer_ = layer;
  if (pendingPixel_) return completePair();
  updateHint();
}

void CalibrationController::completePair() {
  const PendingPixel px = *pendingPixel_;
  const Eigen::Vector3d point = *pendingPoint_;
  clearPending();
  try {
    QString key = repickKey_;
    if (!key.isEmpty() && session_->find(key.toStdString())) {
      session_->replacePair(key.toStdString(), px.videoFrame, px.lidarFrame, px.pixel, point);
      setStatus(tr("Pair %1 re-picked.").arg(key));
    } else {
      key =
          QString::fromStdString(session_->addPair(px.videoFrame, px.lidarFrame, px.pixel, point));
      setStatus(tr("Pair %1 stored (%2 pairs).").arg(key).arg(session_->pairs().size()));
    }
    repickKey_.clear();
    refresh();
    panel_->selectKey(key);
    emit pairStored(key);
  } catch (const std::exception& e) {
    fail(tr("The pair was not stored: %1").arg(QString::fromUtf8(e.what())));
  }
  updateHint();
}

bool CalibrationController::startRepick(const QString& key) {
  if (!ready(tr("re-pick"))) return false;
  if (key.isEmpty() || !session_->find(key.toStdString())) {
    fail(tr("Select a pair to re-pick."));
    return false;
  }
  repickKey_ = key;
  clearPending();
  setPickMode(true);
  refresh();
  setStatus(tr("Click the new pixel and point of pair %1.").arg(key));
  return true;
}

bool CalibrationController::deletePair(const QString& key) {
  if (!ready(tr("delete a pair"))) return false;
  if (key.isEmpty() || !session_->find(key.toStdString())) {
    fail(tr("Select a pair to delete."));
    return false;
  }
  if (repickKey_ == key) repickKey_.clear();
  session_->deletePair(key.toStdString());
  setStatus(tr("Pair %1 deleted (%2 left).").arg(key).arg(session_->pairs().size()));
  refresh();
  return true;
}

bool CalibrationController::solve() {
  if (!ready(tr("solve"))) return false;
  const auto& camera = window_->reviewPanes()->overlayCamera();
  if (!camera || !camera->valid()) {
    fail(tr("Cannot solve: the sequence has no camera intrinsics (RGB_info)."));
    return false;
  }
  const Sequence* seq = window_->sequenceView()->sequence();
  if (seq->lidarTrajectory().empty()) {
    fail(tr("Cannot solve: the sequence has no LiDAR trajectory (the frames' poses)."));
    return false;
  }
  const auto method =
      panel_->methodIndex() == 1 ? calib::PnpMethod::EpnpLm : calib::PnpMethod::RansacLm;
  calib::CalibSolve s;
  try {
    s = session_->solve(*camera, seq->lidarTrajectory(), method);
  } catch (const std::exception& e) {
    fail(tr("Not solved, nothing changed: %1").arg(QString::fromUtf8(e.what())));
    return false;
  }
  lastSolve_ = s;
  solvedValues_.clear();
  for (const auto& p : session_->pairs()) solvedValues_[p.key] = calib::pairValueJson(p);
  session_->storeExtrinsics(s);  // the overlays re-project on the project's change
  // Every LiDAR point projected with the new lidar2cam: the fit is judged by eye.
  if (QAction* lidar = window_->actions()->action("overlay.lidar"); lidar && !lidar->isChecked())
    lidar->setChecked(true);
  setStatus(tr("lidar2cam stored: %1 of %2 pairs inliers, RMS %3 px (Ctrl+Z undoes).")
                .arg(s.result.inlierCount)
                .arg(s.keys.size())
                .arg(s.result.inlierRmsPx, 0, 'f', 2));
  refresh();
  emit solved();
  return true;
}

bool CalibrationController::fitGround() {
  if (!ready(tr("fit the ground"))) return false;
  if (groundJob_) {
    fail(tr("The ground plane fit is already running."));
    return false;
  }
  QString source;
  std::shared_ptr<const PointCloud> cloud;
  try {
    cloud = groundCloud(window_->sequenceView()->sceneLayers()->data(),
                        *window_->sequenceView()->sequence(), window_->playback()->currentFrame(),
                        source);
  } catch (const std::exception& e) {
    fail(tr("Cannot fit the ground: %1").arg(QString::fromUtf8(e.what())));
    return false;
  }
  if (!cloud || cloud->empty()) {
    fail(tr("Cannot fit the ground: no scene map or LiDAR frame loaded yet."));
    return false;
  }
  auto plane = std::make_shared<points::GroundPlane>();
  const void* project = session_.project();
  panel_->setBusy(true);
  groundJob_ = window_->jobs()->submit(
      tr("Fitting the ground plane"),
      [cloud, plane](JobContext& job) { *plane = points::fitGroundPlane(*cloud, {}, job); },
      [this, plane, source, project] {
        groundJob_ = 0;
        panel_->setBusy(false);
        if (!session_ || project != session_.project()) return;  // another sequence by now
        session_->storeGround(*plane);
        setStatus(tr("Ground plane of the %1 stored: %2 inliers.")
                      .arg(source)
                      .arg(plane->inliers.size()));
        refresh();
        emit groundStored();
      },
      [this](const QString& message, bool cancelled) {
        groundJob_ = 0;
        panel_->setBusy(false);
        const QString text = cancelled ? tr("Ground plane fit cancelled.")
                                       : tr("No ground plane, nothing changed: %1").arg(message);
        fail(text);
        emit groundFailed(text);
      });
  setStatus(tr("Fitting the ground plane of the %1 ...").arg(source));
  return true;
}

bool CalibrationController::setGroundHeight(double height) {
  if (!ready(tr("edit the ground"))) return false;
  try {
    session_->setGroundHeight(height);
  } catch (const std::exception& e) {
    fail(QString::fromUtf8(e.what()));
    return false;
  }
  setStatus(tr("Ground height set to %1 m.").arg(height, 0, 'f', 3));
  refresh();
  return true;
}

bool CalibrationController::alignImu() {
  if (!ready(tr("align the IMU"))) return false;
  const pipeline::SceneLayerData* data = window_->sequenceView()->sceneLayers()->data();
  if (!data || data->imu.empty()) {
    fail(tr("Cannot align the IMU: no IMU motion (label file second_person) is loaded."));
    return false;
  }
  // Per LiDAR frame: the IMU root and the centroid of the performer's LiDAR points.
  constexpr std::size_t kMinPoints = 10;
  const std::size_t frames = data->humanPoints.size();
  std::vector<std::optional<Eigen::Vector3d>> imu(frames), lidar(frames);
  int samples = 0;
  for (std::size_t f = 0; f < frames; ++f) {
    const int row = data->imu.rowAt(static_cast<int>(f));
    const auto& pts = data->humanPoints[f];
    if (row < 0 || row >= static_cast<int>(data->imu.motion.trans.size()) ||
        pts.size() < kMinPoints)
      continue;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& p : pts) c += p.cast<double>();
    imu[f] = data->imu.motion.trans[static_cast<std::size_t>(row)];
    lidar[f] = c / static_cast<double>(pts.size());
    ++samples;
  }
  calib::ImuAlignment a;
  try {
    a = calib::alignImuToPerformer(imu, lidar);
  } catch (const std::exception& e) {
    fail(tr("R_WI not aligned, nothing changed (%1 frames with IMU and performer points): %2")
             .arg(samples)
             .arg(QString::fromUtf8(e.what())));
    return false;
  }
  session_->storeImuWorld(a, samples);
  setStatus(tr("R_WI stored from %1 frames.").arg(samples));
  refresh();
  emit imuStored();
  return true;
}

void CalibrationController::refresh() {
  if (!session_) {
    panel_->setRows({});
    panel_->setSolveSummary({});
    panel_->setGroundSummary({}, false, 0);
    panel_->setImuSummary({});
    return;
  }
  session_->reload();
  std::vector<ui::CalibrationPanelRow> rows;
  for (const calib::CalibPair& p : session_->pairs()) {
    ui::CalibrationPanelRow r;
    r.key = QString::fromStdString(p.key);
    r.videoFrame = p.videoFrame;
    r.lidarFrame = p.lidarFrame;
    r.u = p.pixel.x();
    r.v = p.pixel.y();
    r.x = p.point.x();
    r.y = p.point.y();
    r.z = p.point.z();
    r.repicking = r.key == repickKey_;
    // A residual belongs to the pair as it was solved: a re-picked pair has none yet.
    const auto solved = solvedValues_.find(p.key);
    if (lastSolve_ && solved != solvedValues_.end() && solved->second == calib::pairValueJson(p)) {
      if (const calib::PnpResidual* res = lastSolve_->residualOf(p.key)) {
        r.residual = std::isfinite(res->errorPx) ? tr("%1 px").arg(res->errorPx, 0, 'f', 2)
                                                 : tr("behind the camera");
        r.outlier = res->outlier;
      }
    }
    rows.push_back(r);
  }
  panel_->setRows(rows);
  const auto& e = session_->extrinsics();
  QString summary = tr("%1 pairs. ").arg(rows.size());
  if (e && e->pairs > 0)
    summary += tr("Stored lidar2cam: RMS %1 px, %2 of %3 pairs inliers.")
                   .arg(e->inlierRmsPx, 0, 'f', 2)
                   .arg(e->inliers)
                   .arg(e->pairs);
  else if (e)
    summary += tr("Stored lidar2cam (no solve figures).");
  else
    summary += tr("No lidar2cam stored: the overlays use the dataset's.");
  if (session_->unreadableEntries() > 0)
    summary += tr(" %1 stored pairs cannot be read.").arg(session_->unreadableEntries());
  panel_->setSolveSummary(summary);
  if (const auto& g = session_->ground())
    panel_->setGroundSummary(tr("normal (%1, %2, %3), tilt %4 deg, height %5 m, %6 inliers, "
                                "RMS %7 m")
                                 .arg(g->normal.x(), 0, 'f', 4)
                                 .arg(g->normal.y(), 0, 'f', 4)
                                 .arg(g->normal.z(), 0, 'f', 4)
                                 .arg(g->tiltDeg, 0, 'f', 2)
                                 .arg(g->height(), 0, 'f', 3)
                                 .arg(g->inliers)
                                 .arg(g->inlierRms, 0, 'f', 3),
                             true, g->height());
  else
    panel_->setGroundSummary(tr("No ground plane stored."), false, 0);
  if (const auto& w = session_->imuWorld())
    panel_->setImuSummary(tr("yaw %1 deg, offset (%2, %3) m, RMS %4 m over %5 frames")
                              .arg(w->yawDeg, 0, 'f', 2)
                              .arg(w->translation.x(), 0, 'f', 2)
                              .arg(w->translation.y(), 0, 'f', 2)
                              .arg(w->rmsXY, 0, 'f', 3)
                              .arg(w->samples));
  else
    panel_->setImuSummary(tr("No R_WI stored."));
  updateHint();
}

}  // namespace s4d::app
