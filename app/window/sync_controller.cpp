#include "app/window/sync_controller.h"

#include <QAction>
#include <QDockWidget>
#include <QMenu>
#include <QMenuBar>
#include <cmath>

#include "app/jobs/job_runner.h"
#include "app/project/project_session.h"
#include "app/window/action_registry.h"
#include "app/window/main_window.h"
#include "app/window/sequence_view_controller.h"
#include "app/window/timeline_lanes.h"
#include "core/project/command.h"
#include "core/sequence/sequence.h"
#include "core/sync/sequence_sync.h"
#include "widgets/panels/sync_panel.h"
#include "widgets/timeline/timeline_widget.h"

namespace s4d::app {
namespace {

constexpr const char* kSuggestionPrefix = "suggestion/";

QString tr(const char* text) {
  return QObject::tr(text);
}

QString clockLine(const sync::StreamFit& f, const QString& name) {
  if (!f.fit) return tr("%1: %2").arg(name, QString::fromStdString(f.message));
  const auto& segments = f.fit->clock.segments;
  QString line = tr("%1: offset %2 s, drift %3 ppm, %4 pairs, rms %5 ms")
                     .arg(name)
                     .arg(segments.front().model.offset, 0, 'f', 4)
                     .arg(segments.front().model.drift * 1e6, 0, 'f', 1)
                     .arg(f.fit->residuals.size())
                     .arg(f.fit->rms() * 1e3, 0, 'f', 1);
  for (std::size_t k = 1; k < segments.size(); ++k)
    line += tr("; FRAME DROP from %1 s: %2 ms lost")
                .arg(segments[k].streamStart, 0, 'f', 2)
                .arg((segments[k].model.offset - segments[k - 1].model.offset) * 1e3, 0, 'f', 0);
  return line;
}

}  // namespace

SyncController::SyncController(MainWindow* window) : QObject(window), window_(window) {
  setObjectName("syncController");
  ActionRegistry* a = window->actions();
  struct Spec {
    const char* id;
    QString text;
    const char* key;
    std::function<void()> run;
  };
  const std::vector<Spec> specs = {
      {"sync.detect", tr("Detect sync peak suggestions"), "Ctrl+J",
       [this] { detectSuggestions(); }},
      {"sync.acceptAll", tr("Accept all sync suggestions"), "Ctrl+Shift+J",
       [this] { acceptAll(); }},
      {"sync.mark", tr("Mark a sync peak at the playhead (selected lane)"), "K",
       [this] { markAtPlayhead(); }},
      {"sync.delete", tr("Delete the selected sync peak"), "Shift+Del",
       [this] { remove(panel_->selectedId()); }},
      {"sync.fit", tr("Fit and store the clock models"), "Ctrl+Alt+J", [this] { fitClocks(); }},
      {"sync.cancel", tr("Cancel the sync peak detection"), "", [this] { cancelDetection(); }},
  };
  panel_ = new ui::SyncPanel(window);
  auto* dock = new QDockWidget(tr("Sync"), window);
  dock->setObjectName("syncDock");
  dock->setWidget(panel_);
  window->addDockWidget(Qt::RightDockWidgetArea, dock);
  QMenuBar* bar = window->menuBar();
  auto* menu = new QMenu(tr("S&ync"), bar);
  menu->setObjectName("syncMenu");
  QAction* help = nullptr;  // before Help
  for (QAction* m : bar->actions())
    if (m->text().contains(tr("Help"))) help = m;
  if (help)
    bar->insertMenu(help, menu);
  else
    bar->addMenu(menu);
  for (const Spec& s : specs) {
    QAction* action = a->add(s.id, s.text, tr("Sync"), QKeySequence(QString::fromLatin1(s.key)));
    connect(action, &QAction::triggered, this, s.run);
    menu->addAction(action);
  }
  if (auto* view = window->findChild<QMenu*>("viewMenu")) view->addAction(dock->toggleViewAction());
  connect(panel_, &ui::SyncPanel::detectRequested, this, [this] { detectSuggestions(); });
  connect(panel_, &ui::SyncPanel::cancelRequested, this, &SyncController::cancelDetection);
  connect(panel_, &ui::SyncPanel::acceptAllRequested, this, [this] { acceptAll(); });
  connect(panel_, &ui::SyncPanel::confirmRequested, this,
          [this](const QString& id) { confirm(id); });
  connect(panel_, &ui::SyncPanel::markRequested, this, [this] { markAtPlayhead(); });
  connect(panel_, &ui::SyncPanel::deleteRequested, this, [this](const QString& id) { remove(id); });
  connect(panel_, &ui::SyncPanel::fitRequested, this, [this] { fitClocks(); });
  connect(window->timeline(), &ui::TimelineWidget::instantDragged, this,
          [this](const QString& lane, int index, double t) {
            if (lane.startsWith("peaks.")) onPeakDragged(lane, index, t);
          });
  connect(window, &MainWindow::sequenceOpened, this, &SyncController::onSequenceOpened);
  a->loadUserShortcuts();
  setStatus(tr("Open a sequence to synchronise its streams."));
}

SyncController::~SyncController() = default;

void SyncController::onSequenceOpened() {
  cancelDetection();
  if (session_.bind(window_->project(), this, &SyncController::refresh)) {
    setStatus(tr("Detect suggestions (Ctrl+J) or mark peaks with K on a selected lane."));
  } else {
    setStatus(tr("No writable project: sync edits are disabled."));
  }
  refresh();
}

bool SyncController::ready(const QString& what) {
  // The window drops its project before opening another sequence: never use a stale store.
  if (session_.belongsTo(window_->project()) && window_->sequenceView()->sequence()) return true;
  setStatus(tr("Cannot %1: open a sequence with a writable project first.").arg(what));
  return false;
}

void SyncController::setStatus(const QString& text) {
  panel_->setStatus(text);
}

void SyncController::refresh() {
  std::vector<ui::SyncPanelRow> rows;
  if (!session_ || session_.project() != window_->project()) {
    panel_->setRows(rows);
    panel_->setClockSummary({});
    return;
  }
  session_->reload();
  try {
    fit_ = session_->fit();
  } catch (const std::exception& e) {
    fit_ = {};
    setStatus(tr("The fit failed: %1").arg(QString::fromUtf8(e.what())));
  }
  for (const sync::SyncPeak& p : session_->peaks()) {
    const auto r = fit_.residualOf(p.key);
    rows.push_back({QString::fromStdString(p.key), sync::streamName(p.stream), p.time,
                    QString::fromStdString(p.source),
                    r ? QString::asprintf("%+.1f ms", *r * 1e3) : QString()});
  }
  const auto& suggestions = session_->suggestions();
  for (std::size_t i = 0; i < suggestions.size(); ++i)
    rows.push_back({kSuggestionPrefix + QString::number(i), sync::streamName(suggestions[i].stream),
                    suggestions[i].time, "suggestion",
                    tr("score %1").arg(suggestions[i].score, 0, 'f', 2)});
  panel_->setRows(rows);
  panel_->setClockSummary(clockLine(fit_.rgb, tr("video")) + "\n" +
                          clockLine(fit_.mocap, tr("IMU")));
}

bool SyncController::detectSuggestions() {
  if (!ready(tr("detect peaks"))) return false;
  if (detectJob_) {
    setStatus(tr("A detection is already running."));
    return false;
  }
  const std::filesystem::path dir = window_->sequenceView()->sequence()->layout().root;
  auto result = std::make_shared<sync::SequenceSync>();
  const sync::SyncSession* forSession = session_.get();
  panel_->setBusy(true);
  setStatus(tr("Detecting jump peaks..."));
  detectJob_ = window_->jobs()->submit(
      tr("Detecting sync peaks"),
      [dir, result](JobContext& job) { *result = sync::synchronizeSequence(dir, {}, &job); },
      [this, result, forSession] {
        detectJob_ = 0;
        panel_->setBusy(false);
        if (session_.get() != forSession) return;  // another sequence since
        auto suggestions = sync::SyncSession::suggestionsOf(*result);
        const int n = static_cast<int>(suggestions.size());
        session_->setSuggestions(std::move(suggestions));
        refresh();
        setStatus(tr("%1 suggestions: review them, then Accept all (Ctrl+Shift+J).").arg(n));
        emit suggestionsReady(n);
      },
      [this](const QString& message, bool cancelled) {
        detectJob_ = 0;
        panel_->setBusy(false);
        setStatus(cancelled ? tr("Detection cancelled.") : tr("Detection failed: %1").arg(message));
        emit detectionFailed(message, cancelled);
      });
  return true;
}

void SyncController::cancelDetection() {
  if (detectJob_) window_->jobs()->cancel(detectJob_);
}

bool SyncController::acceptAll() {
  if (!ready(tr("accept suggestions"))) return false;
  if (session_->suggestions().empty()) {
    setStatus(tr("No suggestions to accept: detect them first (Ctrl+J)."));
    return false;
  }
  try {
    const std::size_t n = session_->acceptSuggestions();
    setStatus(tr("Stored %1 peaks (the streams' earlier auto peaks replaced).").arg(n));
  } catch (const std::exception& e) {
    setStatus(tr("Cannot store the suggestions: %1").arg(QString::fromUtf8(e.what())));
    return false;
  }
  refresh();
  return true;
}

bool SyncController::confirm(const QString& id) {
  if (!ready(tr("confirm a suggestion")) || !id.startsWith(kSuggestionPrefix)) return false;
  try {
    const std::string key =
        session_->confirmSuggestion(id.mid(QString(kSuggestionPrefix).size()).toULongLong());
    refresh();
    panel_->selectId(QString::fromStdString(key));
    return true;
  } catch (const std::exception& e) {
    setStatus(QString::fromUtf8(e.what()));
    return false;
  }
}

std::optional<sync::PeakStream> SyncController::selectedLaneStream() const {
  const ui::TimelineWidget* tl = window_->timeline();
  const int lane = tl->selectedLane();
  if (lane < 0 || lane >= static_cast<int>(tl->lanes().size())) return std::nullopt;
  QString id = tl->lanes()[static_cast<std::size_t>(lane)].id;
  if (id.startsWith("peaks.")) id = id.mid(6);
  return sync::parseStream(id.toStdString());
}

double SyncController::toStreamTime(sync::PeakStream stream, double masterTime) const {
  const pipeline::StreamClocks& clocks = window_->sequenceView()->streamClocks();
  if (stream == sync::PeakStream::Rgb) return clocks.video.model.toStream(masterTime);
  if (stream == sync::PeakStream::Mocap) return clocks.imu.model.toStream(masterTime);
  return masterTime;
}

bool SyncController::markAtPlayhead() {
  if (!ready(tr("mark a peak"))) return false;
  const auto stream = selectedLaneStream();
  if (!stream) {
    setStatus(tr("Select the LiDAR, video or IMU lane first (Alt+Up / Alt+Down)."));
    return false;
  }
  try {
    const double t = toStreamTime(*stream, window_->timeline()->playheadTime());
    const std::string key = session_->addPeak(*stream, t, "manual");
    refresh();
    panel_->selectId(QString::fromStdString(key));
    setStatus(tr("Marked %1 at %2 s.").arg(QString::fromStdString(key)).arg(t, 0, 'f', 3));
    return true;
  } catch (const std::exception& e) {
    setStatus(QString::fromUtf8(e.what()));
    return false;
  }
}

bool SyncController::remove(const QString& id) {
  if (!ready(tr("delete a peak"))) return false;
  if (id.isEmpty()) {
    setStatus(tr("Select a peak in the Sync dock first."));
    return false;
  }
  try {
    if (id.startsWith(kSuggestionPrefix))
      session_->dropSuggestion(id.mid(QString(kSuggestionPrefix).size()).toULongLong());
    else
      session_->deletePeak(id.toStdString());
  } catch (const std::exception& e) {
    setStatus(QString::fromUtf8(e.what()));
    return false;
  }
  refresh();
  return true;
}

bool SyncController::fitClocks() {
  if (!ready(tr("fit the clocks"))) return false;
  try {
    fit_ = session_->fit();
    session_->storeClocks(fit_);
  } catch (const std::exception& e) {
    setStatus(tr("Cannot fit the clocks: %1").arg(QString::fromUtf8(e.what())));
    return false;
  }
  refresh();
  setStatus(fit_.rgb.frameDrop() || fit_.mocap.frameDrop()
                ? tr("Clocks stored; a frame drop was found (piecewise model).")
                : tr("Clocks stored: the lanes follow the new clock models."));
  emit clocksStored();
  return true;
}

bool SyncController::onPeakDragged(const QString& laneId, int index, double masterTime) {
  if (!ready(tr("move a peak"))) return false;
  const QString stream = laneId.mid(6);
  const auto parsed = sync::parseStream(stream.toStdString());
  if (!parsed || index < 0) return false;
  try {
    // The lane's instants are the stored peaks of that stream in master-time order.
    const ProjectLaneData data =
        readProjectLaneData(window_->project()->store(), window_->sequenceView()->streamClocks());
    int seen = 0;
    for (const PeakMark& p : data.peaks) {
      if (p.stream != stream) continue;
      if (seen++ != index) continue;
      session_->movePeak(p.key.toStdString(), toStreamTime(*parsed, masterTime));
      refresh();
      panel_->selectId(p.key);
      return true;
    }
  } catch (const std::exception& e) {
    setStatus(QString::fromUtf8(e.what()));
  }
  return false;
}

}  // namespace s4d::app
