#include "app/window/evaluation_controller.h"

#include <QAction>
#include <QDockWidget>
#include <QFileDialog>
#include <QMenu>
#include <QMessageBox>
#include <QStatusBar>
#include <QTemporaryDir>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <unordered_map>

#include "app/jobs/job_runner.h"
#include "app/project/project_session.h"
#include "app/project/project_snapshot.h"
#include "app/window/action_registry.h"
#include "app/window/main_window.h"
#include "app/window/review_panes_controller.h"
#include "app/window/scene_layers_controller.h"
#include "app/window/sequence_view_controller.h"
#include "core/base/error.h"
#include "core/body/procedural_body.h"
#include "core/export/export_inputs.h"
#include "core/export/motion_sources.h"
#include "core/sequence/sequence.h"
#include "widgets/layers/trajectory_layer.h"
#include "widgets/panels/metrics_table_panel.h"
#include "widgets/panels/plot_panel.h"
#include "widgets/viewport/viewport_widget.h"

namespace s4d::app {
namespace {

ui::MetricsRow row(const QString& name, const QString& unit, const eval::ErrorStatistics& s) {
  return {name, unit, {s.rmse, s.mean, s.median, s.std, s.min, s.max}};
}

// The body model `--headless eval` uses unless told otherwise (and the 3D view's choice).
BodyModel evaluationBodyModel() {
  if (const char* env = std::getenv("S4D_SMPL_MODEL"); env && *env) return BodyModel::load(env);
  return makeProceduralBodyModel();
}

}  // namespace

EvaluationController::EvaluationController(MainWindow* window) : QObject(window), window_(window) {
  setObjectName("evaluationController");
  ActionRegistry* a = window->actions();
  QAction* truth = a->add("review.evaluate", tr("Evaluate against ground truth"), tr("Review"),
                          QKeySequence(tr("Ctrl+Shift+E")));
  connect(truth, &QAction::triggered, this, [this] { evaluate("ground_truth"); });
  QAction* file =
      a->add("review.evaluateFile", tr("Evaluate against a reference file..."), tr("Review"));
  connect(file, &QAction::triggered, this, &EvaluationController::chooseReferenceFile);
  actions_ = {truth, file};
  panel_ = new ui::MetricsTablePanel(window);
  auto* dock = new QDockWidget(tr("Evaluation"), window);
  dock->setObjectName("evaluationDock");
  dock->setWidget(panel_);
  window->addDockWidget(Qt::RightDockWidgetArea, dock);
  // Below the plots, so the table and the error curves are seen together.
  if (auto* plots = window->findChild<QDockWidget*>("plotDock"))
    window->splitDockWidget(plots, dock, Qt::Vertical);
  connect(window, &MainWindow::sequenceOpened, this, [this] { clear(); });
  // The scene layers reload the trajectory (coloured by speed): colour it by error again.
  connect(window->sequenceView()->sceneLayers(), &SceneLayersController::dataLoaded, this,
          &EvaluationController::colourTrajectory);
  if (auto* menu = window->findChild<QMenu*>("reviewMenu")) {
    menu->addSeparator();
    menu->addActions(actions_);
  }
  if (auto* menu = window->findChild<QMenu*>("viewMenu")) menu->addAction(dock->toggleViewAction());
  a->loadUserShortcuts();
}

void EvaluationController::chooseReferenceFile() {
  const QString file = QFileDialog::getOpenFileName(
      window_, tr("Reference motion"), {},
      tr("Motions (*.npz *.pkl);;SMPL npz (*.npz);;SLOPER4D labels (*.pkl)"));
  if (!file.isEmpty()) evaluate(file);
}

int EvaluationController::evaluate(const QString& reference, eval::TrajectoryAlignment alignment) {
  const auto sequence = window_->sequenceView()->sharedSequence();
  if (!sequence) {
    fail(tr("Open a sequence first."));
    return 0;
  }
  if (reference == "ground_truth" &&
      !std::filesystem::is_regular_file(sequence->layout().root / "ground_truth" / "smpl_gt.npz")) {
    fail(tr("%1 has no ground_truth/smpl_gt.npz: use Review > Evaluate against a reference file.")
             .arg(QString::fromStdString(sequence->layout().root.string())));
    return 0;
  }
  if (job_) window_->jobs()->cancel(job_);
  auto scratch = std::make_shared<QTemporaryDir>();
  ExportInputOptions io;
  if (ProjectSession* project = window_->project()) {
    try {
      io.projectFile = snapshotProject(
          project->store(), std::filesystem::path(scratch->path().toStdString()) / "eval.s4dproj");
    } catch (const std::exception& e) {
      fail(QString::fromUtf8(e.what()));
      return 0;
    }
  }
  auto result = std::make_shared<MotionEvalResult>();
  auto caption = std::make_shared<QString>();
  const std::filesystem::path seqDir = sequence->layout().root;
  const std::string spec = reference.toStdString();
  const int id = window_->jobs()->submit(
      tr("Evaluating against %1").arg(reference),
      [result, caption, seqDir, spec, io, alignment, scratch](JobContext& job) {
        job.reportProgress(0.0, "reading the motions");
        const ExportInputs in = loadExportInputs(seqDir, io);
        const FramedMotion ref =
            readReferenceMotion(in.sequence->layout(), spec, &in.sequence->lidarTimeline());
        const FramedMotion est{in.motion.motion, in.labels.frameNum,
                               "current motion of " + in.sequence->name()};
        job.throwIfCancelled();
        MotionEvalOptions options;
        options.alignment = alignment;
        SubJobContext sub(job, 0.1, 1.0);
        try {
          *result = evaluateMotion(evaluationBodyModel(), est, ref, options, &sub);
        } catch (const InvalidArgument& e) {
          throw FormatError(est.source, e.what());  // as `--headless eval` reports it
        }
        *caption =
            QString::fromStdString(est.source + " vs " + ref.source) +
            QObject::tr(": %1 frames paired (%2 fitted), alignment %3")
                .arg(result->frameIds.size())
                .arg(in.motion.fittedFrames())
                .arg(QString::fromStdString(std::string(eval::trajectoryAlignmentName(alignment))));
      },
      [this, result, caption] {
        job_ = 0;
        show(result, *caption);
      },
      [this](const QString& message, bool cancelled) {
        job_ = 0;
        if (!cancelled) fail(message);
      });
  job_ = id;
  return id;
}

void EvaluationController::show(std::shared_ptr<const MotionEvalResult> result,
                                const QString& caption) {
  const Sequence* seq = window_->sequenceView()->sequence();
  if (!seq) return;
  result_ = std::move(result);
  const MotionEvalResult& r = *result_;
  panel_->setRows(caption, {row("MPJPE", "mm", r.mpjpe), row("PA-MPJPE", "mm", r.paMpjpe),
                            row("G-MPJPE", "mm", r.globalMpjpe), row("ATE", "m", r.ate.statistics),
                            row("RPE", "m", r.rpe.statistics)});
  // Paired frames are LiDAR frame ids (or indices): place each on master time.
  const auto& traj = seq->lidarTrajectory();
  const auto& lidarTimes = seq->lidarTimes();
  std::unordered_map<std::int64_t, int> frameOfId;
  const bool idsFromTrajectory = traj.size() == lidarTimes.size();
  for (std::size_t i = 0; i < lidarTimes.size(); ++i)
    frameOfId[idsFromTrajectory && traj[i].frameId >= 0 ? traj[i].frameId
                                                        : static_cast<std::int64_t>(i)] =
        static_cast<int>(i);
  times_.clear();
  lidarFrames_.clear();
  std::vector<double> mpjpe, pa, global, ate;
  for (std::size_t k = 0; k < r.frameIds.size(); ++k) {
    const auto it = frameOfId.find(r.frameIds[k]);
    if (it == frameOfId.end()) continue;
    lidarFrames_.push_back(it->second);
    times_.push_back(lidarTimes[static_cast<std::size_t>(it->second)]);
    auto at = [k](const std::vector<double>& v) { return k < v.size() ? v[k] : std::nan(""); };
    mpjpe.push_back(at(r.body.mpjpe));
    pa.push_back(at(r.body.paMpjpe));
    global.push_back(at(r.body.globalMpjpe));
    ate.push_back(at(r.ate.errors));
  }
  ui::PlotPanel* plots = window_->reviewPanes()->plotPanel();
  const QString joints = tr("joint error (mm)");
  plots->addCurve("eval.joints", joints, {tr("G-MPJPE"), QColor(255, 90, 90), times_, global});
  plots->addCurve("eval.joints", joints, {tr("MPJPE"), QColor(90, 200, 255), times_, mpjpe});
  plots->addCurve("eval.joints", joints, {tr("PA-MPJPE"), QColor(140, 230, 120), times_, pa});
  plots->addCurve("eval.ate", tr("pelvis ATE (m)"), {tr("ATE"), QColor(255, 200, 80), times_, ate});
  colourTrajectory();
  for (const char* name : {"plotDock", "evaluationDock"})
    if (auto* d = window_->findChild<QDockWidget*>(name)) {
      d->show();
      d->raise();
    }
  window_->statusBar()->showMessage(
      tr("Evaluation: MPJPE %1 mm, PA-MPJPE %2 mm, G-MPJPE %3 mm, ATE rmse %4 m")
          .arg(r.mpjpe.mean, 0, 'f', 1)
          .arg(r.paMpjpe.mean, 0, 'f', 1)
          .arg(r.globalMpjpe.mean, 0, 'f', 1)
          .arg(r.ate.statistics.rmse, 0, 'f', 3),
      10000);
  emit evaluated();
}

void EvaluationController::colourTrajectory() {
  SceneLayersController* layers = window_->sequenceView()->sceneLayers();
  const pipeline::SceneLayerData* data = layers->data();
  if (!result_ || !data || data->performerTrajectory.empty()) return;
  // One value per pose of the performer's trajectory: the G-MPJPE of its LiDAR frame; poses
  // without an evaluated frame take the nearest earlier value (the first one at the start).
  std::vector<double> values(data->performerTrajectory.size(), std::nan(""));
  for (std::size_t k = 0; k < lidarFrames_.size(); ++k) {
    const auto f = static_cast<std::size_t>(lidarFrames_[k]);
    if (f < data->performerIndex.size() && data->performerIndex[f] >= 0 &&
        k < result_->body.globalMpjpe.size())
      values[static_cast<std::size_t>(data->performerIndex[f])] = result_->body.globalMpjpe[k];
  }
  double last = std::nan("");
  for (double& v : values) {
    if (std::isnan(v)) v = last;
    last = v;
  }
  const auto firstKnown =
      std::find_if(values.begin(), values.end(), [](double v) { return !std::isnan(v); });
  if (firstKnown == values.end()) return;
  std::fill(values.begin(), firstKnown, *firstKnown);
  layers->setPerformerTrajectoryValues(std::move(values), tr("G-MPJPE"), tr("mm"));
  window_->viewport()->requestRender();
}

void EvaluationController::clear() {
  if (job_) window_->jobs()->cancel(job_);
  job_ = 0;
  result_.reset();
  times_.clear();
  lidarFrames_.clear();
  panel_->clear(tr("No evaluation yet: Review > Evaluate against ground truth."));
}

void EvaluationController::fail(const QString& message) {
  window_->statusBar()->showMessage(message, 10000);
  emit evaluationFailed(message);
  if (!showErrors_) return;
  auto* box = new QMessageBox(QMessageBox::Warning, tr("Cannot evaluate"), message, QMessageBox::Ok,
                              window_);
  box->setObjectName("evaluationErrorBox");
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->open();
}

}  // namespace s4d::app
