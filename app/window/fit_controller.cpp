#include "app/window/fit_controller.h"

#include <QAction>
#include <QDockWidget>
#include <QFileDialog>
#include <QMenu>
#include <QSettings>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <mutex>

#include "app/jobs/job_runner.h"
#include "app/project/project_session.h"
#include "app/window/action_registry.h"
#include "app/window/main_window.h"
#include "app/window/review_panes_controller.h"
#include "app/window/scene_layers_controller.h"
#include "app/window/sequence_view_controller.h"
#include "core/base/error.h"
#include "core/base/log.h"
#include "core/fit/fit_input.h"
#include "core/fit/fit_point_edits.h"
#include "core/fit/fit_presets.h"
#include "core/pipeline/accepted_fit_motion.h"
#include "core/pipeline/fit_preview_motion.h"
#include "core/pipeline/fit_run.h"
#include "core/pipeline/ground_truth.h"
#include "core/project/project_store.h"
#include "core/project/undo_stack.h"
#include "core/sequence/sequence.h"
#include "widgets/panels/fit_panel.h"
#include "widgets/panels/plot_panel.h"
#include "widgets/timeline/playback_controller.h"

namespace s4d::app {
namespace fs = std::filesystem;

// The fit input of the open sequence, loaded by the first fit and kept while the label file
// and scene map stay the same (fits run one at a time; the mutex guards a cancelled one).
struct FitController::InputCache {
  std::mutex mutex;
  std::string files;  // fingerprint of the files the input was read from
  std::shared_ptr<const fit::FitInput> input;
  std::shared_ptr<const SmplMotion> truth;  // ground_truth/smpl_gt.npz, when present

  std::shared_ptr<const fit::FitInput> get(const fs::path& seq, JobContext& job) {
    std::lock_guard lock(mutex);
    const std::string now = pipeline::fitInputFingerprint(seq, nullptr);
    if (input && now == files) return input;
    input = std::make_shared<const fit::FitInput>(fit::loadFitInput(seq, {}, job));
    truth.reset();
    const fs::path gt = pipeline::groundTruthFile(seq);
    if (fs::exists(gt)) {
      try {
        std::string why;
        if (auto m = pipeline::truthOnFitFrames(pipeline::readGroundTruth(gt), *input, &why))
          truth = std::make_shared<SmplMotion>(std::move(*m));
        else
          log::warning("fit: no ground-truth errors: ", why);
      } catch (const std::exception& e) {
        log::warning("fit: no ground-truth errors: ", e.what());
      }
    }
    files = now;
    return input;
  }
};

namespace {

QString metricsText(const pipeline::FitSummary& s) {
  QStringList parts;
  if (!s.failure.empty()) parts << QObject::tr("failed: %1").arg(QString::fromStdString(s.failure));
  if (s.imuGlobalMpjpe && s.fitGlobalMpjpe)
    parts << QObject::tr("G-MPJPE %1 -> %2 mm")
                 .arg(*s.imuGlobalMpjpe, 0, 'f', 1)
                 .arg(*s.fitGlobalMpjpe, 0, 'f', 1);
  double sum = 0;
  int n = 0;
  for (const double v : s.frameDataRms)
    if (std::isfinite(v)) sum += v, ++n;
  if (n) parts << QObject::tr("RMS %1 mm").arg(1000 * sum / n, 0, 'f', 1);
  parts << QObject::tr("loss %1 -> %2").arg(s.initialLoss, 0, 'g', 3).arg(s.finalLoss, 0, 'g', 3);
  return parts.join(", ");
}

}  // namespace

FitController::FitController(MainWindow* window)
    : QObject(window), window_(window), cache_(std::make_shared<InputCache>()) {
  setObjectName("fitController");
  ActionRegistry* a = window->actions();
  QAction* fitAction =
      a->add("fit.segment", tr("Fit segment (loop range)"), tr("Fit"), QKeySequence(tr("Ctrl+F")));
  QAction* acceptAction =
      a->add("fit.accept", tr("Accept the selected fit"), tr("Fit"), QKeySequence(tr("Alt+A")));
  QAction* rejectAction =
      a->add("fit.reject", tr("Reject the selected fit"), tr("Fit"), QKeySequence(tr("Alt+X")));
  QAction* cancelAction = a->add("fit.cancel", tr("Cancel the queued fits"), tr("Fit"));
  QAction* presetAction = a->add("fit.loadPreset", tr("Load a fit preset file..."), tr("Fit"));
  panel_ = new ui::FitPanel(window);
  auto* dock = new QDockWidget(tr("Fit"), window);
  dock->setObjectName("fitDock");
  dock->setWidget(panel_);
  window->addDockWidget(Qt::RightDockWidgetArea, dock);
  if (auto* plots = window->findChild<QDockWidget*>("plotDock"))
    window->tabifyDockWidget(plots, dock);
  connect(fitAction, &QAction::triggered, this, [this] { fitLoopRange(); });
  connect(acceptAction, &QAction::triggered, this, [this] { accept(panel_->selectedKey()); });
  connect(rejectAction, &QAction::triggered, this, [this] { reject(panel_->selectedKey()); });
  connect(cancelAction, &QAction::triggered, this, &FitController::cancelAll);
  connect(panel_, &ui::FitPanel::fitRequested, this, [this] { fitLoopRange(); });
  connect(panel_, &ui::FitPanel::acceptRequested, this, &FitController::accept);
  connect(panel_, &ui::FitPanel::rejectRequested, this, &FitController::reject);
  connect(panel_, &ui::FitPanel::cancelRequested, this, &FitController::cancelAll);
  connect(panel_, &ui::FitPanel::selectionChanged, this, &FitController::preview);
  connect(panel_, &ui::FitPanel::presetChosen, this, &FitController::choosePreset);
  connect(panel_, &ui::FitPanel::presetFileRequested, this, &FitController::loadPresetFile);
  connect(presetAction, &QAction::triggered, this, &FitController::loadPresetFile);
  // This controller owns the fitted body (accepted fits plus the previewed one).
  window->reviewPanes()->setFittedBodyOwner(this);
  connect(window, &MainWindow::sequenceOpened, this, &FitController::onSequenceOpened);
  connect(window->sequenceView()->sceneLayers(), &SceneLayersController::dataLoaded, this,
          &FitController::refresh);
  if (auto* menu = window->findChild<QMenu*>("reviewMenu")) {
    menu->addSeparator();
    menu->addActions({fitAction, acceptAction, rejectAction, cancelAction, presetAction});
  }
  // The remembered preset; a file gone since falls back to the defaults.
  const QString remembered = QSettings().value("fit/preset", "default").toString();
  if (!choosePreset(remembered)) choosePreset("default");
  if (auto* menu = window->findChild<QMenu*>("viewMenu")) menu->addAction(dock->toggleViewAction());
  a->loadUserShortcuts();
}

FitController::~FitController() = default;

void FitController::onSequenceOpened() {
  queue_.clear();
  cache_ = std::make_shared<InputCache>();  // a running fit keeps the old one
  previewKey_.clear();
  shownSignature_.clear();
  disconnect(projectConnection_);
  if (ProjectSession* p = window_->project())
    projectConnection_ = connect(p, &ProjectSession::changed, this, &FitController::refresh);
  refresh();
}

void FitController::setStatus(const QString& text) {
  panel_->setStatus(text);
}

bool FitController::choosePreset(const QString& nameOrFile) {
  QStringList builtins;
  for (const std::string& n : fit::builtinFitPresetNames()) builtins << QString::fromStdString(n);
  try {
    options_ = fit::resolveFitPreset(nameOrFile.toStdString());
  } catch (const std::exception& e) {
    setStatus(tr("Preset not used: %1").arg(QString::fromUtf8(e.what())));
    panel_->setPresets(builtins, preset_);
    return false;
  }
  preset_ = nameOrFile;
  QSettings().setValue("fit/preset", preset_);
  panel_->setPresets(builtins, preset_);
  setStatus(tr("New fits use the preset %1 (k = %2, %3 iterations x %4 rounds).")
                .arg(preset_)
                .arg(options_.segmentFrames)
                .arg(options_.iterations)
                .arg(options_.outerRounds));
  return true;
}

void FitController::loadPresetFile() {
  const QString file = QFileDialog::getOpenFileName(window_, tr("Load a fit preset"), QString(),
                                                    tr("Fit presets (*.json);;All files (*)"));
  if (file.isEmpty()) {
    choosePreset(preset_);  // the picker shows the preset in use again
    return;
  }
  choosePreset(file);
}

bool FitController::fitLoopRange() {
  ui::PlaybackController* pb = window_->playback();
  if (pb->hasLoop()) return fitFrames(pb->loopFirst(), pb->loopLast());
  const int first = pb->currentFrame();
  return fitFrames(first, std::min(pb->frameCount() - 1, first + options_.segmentFrames - 1));
}

bool FitController::fitFrames(int firstFrame, int lastFrame) {
  const pipeline::SceneLayerData* data = window_->sequenceView()->sceneLayers()->data();
  const Sequence* seq = window_->sequenceView()->sequence();
  ProjectSession* project = window_->project();
  if (!seq || !project || !data || data->imu.empty()) {
    setStatus(tr("Nothing to fit yet: open a sequence with a project and IMU motion."));
    return false;
  }
  Request r;
  r.first = r.last = -1;
  for (int f = std::max(0, firstFrame); f <= lastFrame; ++f) {
    const int row = data->imu.rowAt(f);
    if (row < 0) continue;
    if (r.first < 0 || row < r.first) r.first = row;
    r.last = std::max(r.last, row);
  }
  if (r.first < 0 || r.last - r.first + 1 < 3) {
    setStatus(tr("Frames %1..%2 have fewer than 3 labelled frames to fit.")
                  .arg(firstFrame)
                  .arg(lastFrame));
    return false;
  }
  try {
    r.fingerprint = pipeline::fitInputFingerprint(seq->layout().root, &project->store());
    r.edits = pipeline::readHumanPointEdits(project->store());
    r.projectFile = project->store().file().string();
  } catch (const std::exception& e) {
    setStatus(QString::fromUtf8(e.what()));
    return false;
  }
  queue_.push_back(std::move(r));
  startNext();
  refresh();
  return true;
}

void FitController::startNext() {
  if (runningJob_ || queue_.empty()) return;
  const Sequence* seq = window_->sequenceView()->sequence();
  if (!seq) {
    queue_.clear();
    return;
  }
  running_ = queue_.front();
  queue_.pop_front();
  auto records = std::make_shared<std::vector<pipeline::FitRecord>>();
  const fs::path root = seq->layout().root;
  const auto cache = cache_;
  const Request req = running_;
  const fit::FitOptions options = options_;
  runningJob_ = window_->jobs()->submit(
      tr("Fitting frames %1..%2").arg(req.first).arg(req.last),
      [cache, root, req, options, records](JobContext& job) {
        SubJobContext loadJob(job, 0.0, 0.1);
        std::shared_ptr<const fit::FitInput> input = cache->get(root, loadJob);
        if (!req.edits.empty()) {  // the annotator's point edits, on a copy of the cached input
          auto edited = std::make_shared<fit::FitInput>(*input);
          fit::applyHumanPointEdits(*edited, req.edits, fit::sequenceLidarFrameLoader(root),
                                    req.projectFile);
          input = std::move(edited);
        }
        SubJobContext fitJob(job, 0.1, 1.0);
        pipeline::FitRunRequest run;
        run.first = req.first;
        run.last = req.last;
        run.options = options;
        run.fingerprint = req.fingerprint;
        run.truth = cache->truth.get();
        *records = pipeline::runFit(*input, run, fitJob).records;
      },
      [this, records, root] {
        runningJob_ = 0;
        // A fit of a sequence closed meanwhile is dropped, never stored in the new project.
        const Sequence* now = window_->sequenceView()->sequence();
        ProjectSession* project = now && now->layout().root == root ? window_->project() : nullptr;
        QString last;
        if (project) {
          for (const pipeline::FitRecord& r : *records) {
            project->push(pipeline::storeFitRecordCommand(r));
            last = QString::fromStdString(r.key);
          }
        }
        if (!last.isEmpty()) {
          previewKey_ = last;
          int failed = 0;
          for (const pipeline::FitRecord& r : *records) failed += r.state == "failed" ? 1 : 0;
          setStatus(failed == 0
                        ? tr("Fitted %1 segment(s): review and accept (Alt+A) or reject (Alt+X).")
                              .arg(records->size())
                        : tr("Fitted %1 segment(s), %2 failed (they keep the IMU motion and cannot "
                             "be accepted; see the Fit dock): review the others (Alt+A / Alt+X).")
                              .arg(records->size())
                              .arg(failed));
          emit fitStored(last);
        }
        refresh();
        startNext();
      },
      [this](const QString& message, bool cancelled) {
        runningJob_ = 0;
        setStatus(cancelled ? tr("Fit cancelled.") : tr("Fit failed: %1").arg(message));
        if (!cancelled) emit fitFailed(message);
        refresh();
        startNext();
      });
}

void FitController::cancelAll() {
  queue_.clear();
  if (runningJob_) window_->jobs()->cancel(runningJob_);
  refresh();
}

bool FitController::accept(const QString& key) {
  ProjectSession* p = window_->project();
  if (!p || key.isEmpty()) return false;
  try {
    p->push(pipeline::setFitStateCommand(p->store(), key.toStdString(), "accepted"));
  } catch (const std::exception& e) {
    setStatus(QString::fromUtf8(e.what()));
    return false;
  }
  return true;
}

bool FitController::reject(const QString& key) {
  ProjectSession* p = window_->project();
  if (!p || key.isEmpty()) return false;
  try {
    p->push(pipeline::setFitStateCommand(p->store(), key.toStdString(), "rejected"));
  } catch (const std::exception& e) {
    setStatus(QString::fromUtf8(e.what()));
    return false;
  }
  return true;
}

bool FitController::isStale(const pipeline::FitSummary& s) const {
  return !s.fingerprint.empty() && !currentFingerprint_.empty() &&
         s.fingerprint != currentFingerprint_;
}

void FitController::preview(const QString& key) {
  previewKey_ = key;
  showPreview();
}

void FitController::refresh() {
  ProjectSession* p = window_->project();
  const Sequence* seq = window_->sequenceView()->sequence();
  summaries_.clear();
  currentFingerprint_.clear();
  if (p && seq) {
    try {
      summaries_ = pipeline::readFitSummaries(p->store());
      currentFingerprint_ = pipeline::fitInputFingerprint(seq->layout().root, &p->store());
    } catch (const std::exception& e) {
      setStatus(QString::fromUtf8(e.what()));
    }
  }
  std::vector<ui::FitPanelRow> rows;
  for (const pipeline::FitSummary& s : summaries_) {
    QString state = QString::fromStdString(s.state);
    if (isStale(s)) state += tr(" (stale)");
    rows.push_back({QString::fromStdString(s.key), QString("%1..%2").arg(s.first).arg(s.last),
                    state, metricsText(s), QString("%1 s").arg(s.seconds, 0, 'f', 1),
                    s.state != "failed"});
  }
  if (runningJob_)
    rows.push_back({{},
                    QString("%1..%2").arg(running_.first).arg(running_.last),
                    tr("running"),
                    {},
                    {},
                    false});
  for (const Request& r : queue_)
    rows.push_back({{}, QString("%1..%2").arg(r.first).arg(r.last), tr("queued"), {}, {}, false});
  const QString keep = previewKey_;
  panel_->setRows(rows);
  panel_->selectKey(keep);
  previewKey_ = keep;
  showPreview();
  emit summariesChanged();
}

void FitController::showPreview() {
  SceneLayersController* layers = window_->sequenceView()->sceneLayers();
  const pipeline::SceneLayerData* data = layers->data();
  ProjectSession* p = window_->project();
  const pipeline::FitSummary* shown = nullptr;
  for (const auto& s : summaries_)
    if (QString::fromStdString(s.key) == previewKey_) shown = &s;
  showCurves(shown);
  if (!data || !p) {
    shownSignature_.clear();
    if (layers->hasAcceptedFit()) layers->setAcceptedFitMotion(nullptr);
    return;
  }
  try {
    // Re-read the motions only when the accepted set, the previewed fit or the data changed.
    std::string signature = pipeline::acceptedFitSignature(p->store()) + "#" +
                            std::to_string(reinterpret_cast<std::uintptr_t>(data));
    if (shown && shown->state != "rejected") signature += "#" + shown->key;
    if (signature == shownSignature_) return;
    std::optional<pipeline::FitRecord> extra;
    if (shown && shown->state != "rejected")
      extra = pipeline::readFitMotion(p->store(), shown->key);
    layers->setAcceptedFitMotion(std::make_shared<const pipeline::FrameMotion>(
        pipeline::fitPreviewMotion(*data, p->store(), extra ? &*extra : nullptr)));
    shownSignature_ = std::move(signature);
  } catch (const std::exception& e) {
    log::warning("fit preview: ", e.what());
    shownSignature_.clear();
    layers->setAcceptedFitMotion(nullptr);
  }
}

void FitController::showCurves(const pipeline::FitSummary* s) {
  ui::PlotPanel* plots = window_->reviewPanes()->plotPanel();
  const pipeline::SceneLayerData* data = window_->sequenceView()->sceneLayers()->data();
  if (!plots) return;
  if (!s || !data || s->frameDataRms.empty()) {
    plots->removePlot("fit.rms");
    return;
  }
  const std::vector<int> frameOf = pipeline::lidarFrameOfRow(data->imu);
  const auto& times = window_->playback()->frameTimes();
  const auto curve = [&](const QString& name, const QColor& colour, const std::vector<double>& v) {
    ui::PlotCurve c{name, colour, {}, {}};
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::size_t row = static_cast<std::size_t>(s->first) + i;
      const int f = row < frameOf.size() ? frameOf[row] : -1;
      if (f < 0 || static_cast<std::size_t>(f) >= times.size()) continue;
      c.times.push_back(times[static_cast<std::size_t>(f)]);
      c.values.push_back(1000 * v[i]);
    }
    return c;
  };
  ui::Plot plot{
      "fit.rms", tr("fit %1..%2: points to body RMS (mm)").arg(s->first).arg(s->last), {}};
  plot.curves.push_back(curve(tr("IMU (before)"), QColor(120, 160, 230), s->frameDataRmsImu));
  plot.curves.push_back(curve(tr("fit (after)"), QColor(230, 120, 20), s->frameDataRms));
  plots->setPlot(std::move(plot));
}

}  // namespace s4d::app
