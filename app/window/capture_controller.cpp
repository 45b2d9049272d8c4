#include "app/window/capture_controller.h"

#include <QAction>
#include <QCheckBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QSpinBox>
#include <QStatusBar>
#include <algorithm>
#include <filesystem>
#include <memory>

#include "app/jobs/job_runner.h"
#include "app/project/project_session.h"
#include "app/window/action_registry.h"
#include "app/window/main_window.h"
#include "app/window/sequence_view_controller.h"
#include "core/base/log.h"
#include "core/mapping/map_input.h"
#include "core/mapping/refined_trajectory.h"
#include "core/mapping/trajectory_review.h"
#include "core/pipeline/capture_labels.h"
#include "core/pipeline/capture_steps.h"
#include "core/project/command.h"
#include "core/sequence/capture_status.h"
#include "core/sequence/sequence.h"
#include "widgets/layers/trajectory_layer.h"
#include "widgets/panels/inspector_panel.h"
#include "widgets/timeline/playback_controller.h"

namespace s4d::app {
namespace fs = std::filesystem;

namespace {
QString qs(const fs::path& p) {
  return QString::fromStdString(p.string());
}
}  // namespace

CaptureController::CaptureController(MainWindow* window) : QObject(window), window_(window) {
  setObjectName("captureController");
  ActionRegistry* a = window->actions();
  const QString cat = tr("Capture");
  QAction* map =
      a->add("capture.map", tr("Build scene &map..."), cat, QKeySequence(tr("Ctrl+Shift+M")));
  QAction* check =
      a->add("capture.trajcheck", tr("Check &trajectory"), cat, QKeySequence(tr("Ctrl+Shift+T")));
  QAction* detect =
      a->add("capture.detect", tr("Detect &people"), cat, QKeySequence(tr("Ctrl+Shift+P")));
  QAction* bvh =
      a->add("capture.bvh", tr("Convert &BVH to SMPL"), cat, QKeySequence(tr("Ctrl+Shift+B")));
  QAction* labels = a->add("capture.labels", tr("Write &labels (for sync, fit, export)"), cat,
                           QKeySequence(tr("Ctrl+Shift+L")));
  QAction* accept = a->add("capture.acceptRefined", tr("&Accept refined poses (loop range)"), cat,
                           QKeySequence(tr("Ctrl+Shift+A")));
  QAction* cancel = a->add("capture.cancel", tr("&Cancel the capture step"), cat);
  connect(map, &QAction::triggered, this, &CaptureController::showMapDialog);
  connect(check, &QAction::triggered, this, [this] { checkTrajectory(); });
  connect(detect, &QAction::triggered, this, [this] { detectPeople(); });
  connect(bvh, &QAction::triggered, this, &CaptureController::convertBvh);
  connect(labels, &QAction::triggered, this, &CaptureController::writeLabels);
  connect(accept, &QAction::triggered, this, &CaptureController::acceptRefinedInLoop);
  connect(cancel, &QAction::triggered, this, &CaptureController::cancelRunning);
  auto* menu = new QMenu(tr("&Capture"), window);
  menu->setObjectName("captureMenu");
  menu->addActions({map, check, detect, bvh, labels});
  menu->addSeparator();
  menu->addActions({accept, cancel});
  QMenu* review = window->findChild<QMenu*>("reviewMenu");
  if (review)
    window->menuBar()->insertMenu(review->menuAction(), menu);
  else
    window->menuBar()->addMenu(menu);
  connect(window, &MainWindow::sequenceOpened, this, &CaptureController::onSequenceOpened);
  a->loadUserShortcuts();
}

bool CaptureController::refuse(const QString& step, const QString& message) {
  window_->statusBar()->showMessage(message, 10000);
  log::warning("capture: ", message.toStdString());
  if (interactive_) {
    auto* box =
        new QMessageBox(QMessageBox::Warning, tr("Capture"), message, QMessageBox::Ok, window_);
    box->setObjectName("captureErrorBox");
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->open();
  }
  emit stepFailed(step, message, false);
  return false;
}

bool CaptureController::mayWrite(const QString& file) {
  if (!fs::exists(file.toStdString())) return true;
  if (confirm_) return confirm_(file);
  if (!interactive_) return false;
  return QMessageBox::question(window_, tr("Replace file?"),
                               tr("%1 exists. Replace it?").arg(file)) == QMessageBox::Yes;
}

int CaptureController::submit(const QString& step, const QString& title,
                              std::function<void(JobContext&)> work, std::function<QString()> done,
                              bool reopen) {
  if (running_) {
    refuse(step, tr("A capture step is running; wait for it or cancel it (Esc)."));
    return 0;
  }
  running_ = window_->jobs()->submit(
      title, std::move(work),
      [this, step, done, reopen] {
        running_ = 0;
        const QString message = done();
        window_->statusBar()->showMessage(message, 10000);
        log::info("capture: ", message.toStdString());
        emit stepFinished(step, message);
        if (reopen) reopenKeepingFrame();
      },
      [this, step](const QString& message, bool cancelled) {
        running_ = 0;
        if (cancelled) {
          window_->statusBar()->showMessage(tr("Cancelled; nothing was written."), 5000);
          emit stepFailed(step, message, true);
          return;
        }
        refuse(step, message);
      });
  return running_;
}

void CaptureController::cancelRunning() {
  if (running_) window_->jobs()->cancel(running_);
}

void CaptureController::reopenKeepingFrame() {
  const Sequence* seq = window_->sequenceView()->sequence();
  if (!seq) return;
  const int frame = window_->playback()->currentFrame();
  auto once = std::make_shared<QMetaObject::Connection>();
  *once = connect(window_, &MainWindow::sequenceOpened, this, [this, frame, once] {
    disconnect(*once);
    window_->playback()->setCurrentFrame(frame);
  });
  window_->openSequence(qs(seq->layout().root));
}

void CaptureController::showMapDialog() {
  if (!interactive_) return void(buildSceneMap({}));
  QDialog dialog(window_);
  dialog.setWindowTitle(tr("Build scene map"));
  auto* form = new QFormLayout(&dialog);
  auto* voxel = new QDoubleSpinBox(&dialog);
  voxel->setRange(0.01, 1.0);
  voxel->setSingleStep(0.01);
  voxel->setDecimals(3);
  voxel->setSuffix(" m");
  CaptureMapSettings s;
  voxel->setValue(s.voxel);
  auto* mesh = new QCheckBox(tr("also build the surface mesh (TSDF, PLY)"), &dialog);
  mesh->setChecked(s.mesh);
  auto* meshVoxel = new QDoubleSpinBox(&dialog);
  meshVoxel->setRange(0.02, 1.0);
  meshVoxel->setSingleStep(0.01);
  meshVoxel->setDecimals(3);
  meshVoxel->setSuffix(" m");
  meshVoxel->setValue(s.meshVoxel);
  auto* stride = new QSpinBox(&dialog);
  stride->setRange(1, 100);
  stride->setValue(s.frameStride);
  form->addRow(tr("Map voxel"), voxel);
  form->addRow(mesh);
  form->addRow(tr("Mesh voxel"), meshVoxel);
  form->addRow(tr("Use every k-th frame"), stride);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dialog);
  form->addRow(buttons);
  connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
  connect(mesh, &QCheckBox::toggled, meshVoxel, &QWidget::setEnabled);
  if (dialog.exec() != QDialog::Accepted) return;
  buildSceneMap({voxel->value(), mesh->isChecked(), meshVoxel->value(), stride->value()});
}

int CaptureController::buildSceneMap(const CaptureMapSettings& settings) {
  const Sequence* seq = window_->sequenceView()->sequence();
  if (!seq) return refuse("map", tr("Open a sequence first.")), 0;
  if (seq->layout().lidarFramesDir.empty() || seq->layout().lidarTrajectory.empty())
    return refuse("map",
                  tr("%1: the map needs lidar_data/lidar_frames_rot/ and lidar_trajectory.txt")
                      .arg(qs(seq->layout().root))),
           0;
  auto request = std::make_shared<pipeline::MapBuildRequest>();
  request->sequence = seq->layout().root;
  request->map.voxelSize = settings.voxel;
  request->map.frameStride = settings.frameStride;
  request->mesh = settings.mesh;
  request->meshOptions.tsdf.voxelSize = settings.meshVoxel;
  request->meshOptions.frameStride = settings.frameStride;
  try {
    request->map.check();
    request->meshOptions.check();
  } catch (const std::exception& e) {
    return refuse("map", QString::fromUtf8(e.what())), 0;
  }
  if (!mayWrite(qs(pipeline::defaultMapPath(request->sequence))) ||
      (settings.mesh && !mayWrite(qs(pipeline::defaultMeshPath(request->sequence)))))
    return refuse("map", tr("The scene map was not rebuilt: its file exists.")), 0;
  request->overwrite = true;
  if (ProjectSession* project = window_->project()) {
    try {  // frames at their accepted refined poses
      request->refined = mapping::readRefinedPoses(project->store());
    } catch (const std::exception& e) {
      return refuse("map", QString::fromUtf8(e.what())), 0;
    }
  }
  auto outcome = std::make_shared<pipeline::MapBuildOutcome>();
  return submit(
      "map", tr("Building the scene map"),
      [request, outcome](JobContext& job) {
        *outcome = pipeline::buildSceneMapFiles(*request, job);
      },
      [outcome] {
        QString m = tr("Scene map: %1 points from %2 frames (%3 voxels carved) -> %4")
                        .arg(outcome->points)
                        .arg(outcome->stats.framesUsed)
                        .arg(outcome->stats.carvedVoxels)
                        .arg(qs(outcome->map.filename()));
        if (outcome->refinedFrames)
          m += tr(" (%1 frames at accepted refined poses)").arg(outcome->refinedFrames);
        if (!outcome->mesh.empty())
          m += tr("; mesh %1 faces -> %2")
                   .arg(outcome->meshStats.faces)
                   .arg(qs(outcome->mesh.filename()));
        return m;
      },
      true);
}

int CaptureController::checkTrajectory(const mapping::TrajectoryCheckOptions& options) {
  const Sequence* seq = window_->sequenceView()->sequence();
  if (!seq) return refuse("trajcheck", tr("Open a sequence first.")), 0;
  if (!window_->project())
    return refuse("trajcheck",
                  tr("The trajectory check stores review items: it needs a writable project.")),
           0;
  try {
    options.check();
  } catch (const std::exception& e) {
    return refuse("trajcheck", QString::fromUtf8(e.what())), 0;
  }
  const fs::path root = seq->layout().root;
  auto result = std::make_shared<mapping::TrajectoryCheckResult>();
  return submit(
      "trajcheck", tr("Checking the trajectory"),
      [root, options, result](JobContext& job) {
        const mapping::MapInput input = mapping::openSequenceMapInput(root);
        *result = mapping::checkTrajectory(input, options, job);
      },
      [this, result] {
        const std::size_t flagged = result->flaggedCount();
        ProjectSession* project = window_->project();
        if (flagged && project) project->push(mapping::trajectoryReviewCommand(*result));
        return tr("Trajectory check: %1 frames checked, %2 flagged%3")
            .arg(result->frames.size())
            .arg(flagged)
            .arg(flagged ? tr(" (review items on the timeline; Ctrl+Shift+A accepts refined poses)")
                         : QString());
      },
      false);
}

int CaptureController::detectPeople(int stride) {
  const Sequence* seq = window_->sequenceView()->sequence();
  if (!seq) return refuse("detect", tr("Open a sequence first.")), 0;
  if (seq->layout().video.empty())
    return refuse("detect",
                  tr("%1: the sequence has no video (rgb_data/*.MP4)").arg(qs(seq->layout().root))),
           0;
  auto request = std::make_shared<pipeline::DetectRequest>();
  request->sequence = seq->layout().root;
  request->run.stride = stride;
  if (!mayWrite(qs(pipeline::defaultDetectionsPath(request->sequence, false))))
    return refuse("detect", tr("The detections were not replaced: their file exists.")), 0;
  request->overwrite = true;
  auto outcome = std::make_shared<pipeline::DetectOutcome>();
  return submit(
      "detect", tr("Detecting people"),
      [request, outcome](JobContext& job) {
        *outcome = pipeline::detectPeopleToFile(*request, job);
      },
      [outcome] {
        return tr("Detect people: %1 boxes on %2 frames (%3 frames/s) -> %4; Tracks > Ctrl+T "
                  "tracks them")
            .arg(outcome->result.detections.size())
            .arg(outcome->result.framesCovered)
            .arg(outcome->result.framesPerSecond(), 0, 'f', 1)
            .arg(qs(outcome->out.filename()));
      },
      true);
}

int CaptureController::convertBvh() {
  const Sequence* seq = window_->sequenceView()->sequence();
  if (!seq) return refuse("bvh", tr("Open a sequence first.")), 0;
  const fs::path bvh = seq->layout().mocapBvh;
  if (bvh.empty())
    return refuse("bvh", tr("%1: no BVH in mocap_data/").arg(qs(seq->layout().root))), 0;
  auto request = std::make_shared<pipeline::BvhConvertRequest>();
  request->bvh = bvh;
  if (!mayWrite(qs(pipeline::defaultMotionPath(bvh))))
    return refuse("bvh", tr("The IMU motion was not replaced: its file exists.")), 0;
  request->overwrite = true;
  auto outcome = std::make_shared<pipeline::BvhConvertOutcome>();
  return submit(
      "bvh", tr("Converting the BVH to SMPL"),
      [request, outcome](JobContext& job) { *outcome = pipeline::convertBvhToFile(*request, job); },
      [outcome] {
        return tr("BVH to SMPL: %1 skeleton, %2 frames at %3 fps -> %4")
            .arg(QString::fromStdString(outcome->result.map.family))
            .arg(outcome->result.motion.size())
            .arg(outcome->result.motion.framerate, 0, 'f', 1)
            .arg(qs(outcome->out.filename()));
      },
      true);
}

int CaptureController::writeLabels() {
  const Sequence* seq = window_->sequenceView()->sequence();
  if (!seq) return refuse("labels", tr("Open a sequence first.")), 0;
  const SequenceLayout& layout = seq->layout();
  if (layout.imuNpz.empty())
    return refuse("labels", tr("%1: no IMU motion (mocap_data/*.npz); run Capture > Convert BVH "
                               "to SMPL first")
                                .arg(qs(layout.root))),
           0;
  auto request = std::make_shared<pipeline::CaptureLabelsRequest>();
  request->sequence = layout.root;
  if (ProjectSession* project = window_->project()) {
    try {  // the IMU clock, R_WI and accepted refined poses, read here on the GUI thread
      pipeline::readProjectInputs(project->store(), *request);
    } catch (const std::exception& e) {
      return refuse("labels", QString::fromUtf8(e.what())), 0;
    }
  }
  if (!mayWrite(qs(pipeline::defaultLabelsPath(request->sequence))))
    return refuse("labels", tr("The labels were not replaced: their file exists.")), 0;
  request->overwrite = true;
  auto outcome = std::make_shared<pipeline::CaptureLabelsOutcome>();
  return submit(
      "labels", tr("Writing the labels"),
      [request, outcome](JobContext& job) {
        *outcome = pipeline::writeCaptureLabels(*request, job);
      },
      [outcome] {
        QString m = tr("Labels: %1 of %2 LiDAR frames with the IMU motion%3%4, %5 with performer "
                       "points -> %6")
                        .arg(outcome->labelledFrames)
                        .arg(outcome->lidarFrames)
                        .arg(outcome->synced ? tr(" (synced)") : tr(" (not synced)"))
                        .arg(outcome->placed ? tr(" placed by R_WI") : QString())
                        .arg(outcome->pointFrames)
                        .arg(qs(outcome->out.filename()));
        for (const auto& note : outcome->notes) m += "; " + QString::fromStdString(note);
        return m;
      },
      true);
}

int CaptureController::acceptRefined(int first, int last) {
  ProjectSession* project = window_->project();
  if (!project) return refuse("accept", tr("Accepting refined poses needs a writable project.")), 0;
  if (first < 0 || last < first) return refuse("accept", tr("No frame range to accept.")), 0;
  mapping::AcceptRefinedResult r;
  try {
    auto command = mapping::acceptRefinedPosesCommand(project->store(), std::size_t(first),
                                                      std::size_t(last), &r);
    if (command) project->push(std::move(command));
  } catch (const std::exception& e) {
    return refuse("accept", QString::fromUtf8(e.what())), 0;
  }
  const QString message =
      r.accepted ? tr("Accepted %1 refined poses in frames %2-%3 (undo: Ctrl+Z)")
                       .arg(r.accepted)
                       .arg(first)
                       .arg(last)
                 : tr("No proposed refined poses in frames %1-%2").arg(first).arg(last);
  window_->statusBar()->showMessage(message, 8000);
  emit stepFinished("accept", message);
  return static_cast<int>(r.accepted);
}

int CaptureController::acceptRefinedInLoop() {
  const auto* pb = window_->playback();
  if (pb->hasLoop()) return acceptRefined(pb->loopFirst(), pb->loopLast());
  return acceptRefined(0, std::max(0, pb->frameCount() - 1));
}

void CaptureController::onSequenceOpened() {
  hints_.clear();
  const Sequence* seq = window_->sequenceView()->sequence();
  if (!seq) return;
  ui::InspectorPanel::Rows rows;
  for (const CaptureHint& h : captureHints(seq->layout())) {
    rows.emplace_back(QString::fromStdString(h.missing), QString::fromStdString(h.remedy));
    hints_ << QString::fromStdString(h.missing + ": " + h.remedy);
  }
  window_->inspector()->setSection(tr("Capture"), rows);
  if (!hints_.isEmpty() && isRawCapture(seq->layout()))
    window_->statusBar()->showMessage(tr("Raw capture: %1").arg(hints_.join("; ")), 15000);
  disconnect(projectConnection_);
  if (ProjectSession* p = window_->project())
    projectConnection_ =
        connect(p, &ProjectSession::changed, this, &CaptureController::refreshTrajectoryLayer);
  refreshTrajectoryLayer();
}

// The sensor trajectory as the studio uses it: the file's poses with the accepted refinements.
void CaptureController::refreshTrajectoryLayer() {
  const Sequence* seq = window_->sequenceView()->sequence();
  ProjectSession* project = window_->project();
  if (!seq || !project) return;
  try {
    const auto refined = mapping::readRefinedPoses(project->store());
    window_->sequenceView()->trajectoryLayer()->setTrajectory(
        mapping::refinedTrajectory(seq->lidarTrajectory(), refined));
    window_->sequenceView()->trajectoryLayer()->setCurrentIndex(
        window_->playback()->currentFrame());
  } catch (const std::exception& e) {
    log::warning("capture: refined trajectory not shown: ", e.what());
  }
}

}  // namespace s4d::app
