#pragma once
// Synchronisation in the GUI: the Sync dock lists the jump peaks of every stream
// with their residuals after the fit; Sync > Detect suggestions (Ctrl+J) runs the detector
// on the job runner (progress, cancel); Accept all (Ctrl+Shift+J) stores them; K marks a
// peak at the playhead on the timeline's selected lane; Shift+Del deletes the selected peak;
// Fit clocks (Ctrl+Alt+J) fits and stores sync.clock, after which the lanes re-place (the review
// panes re-read the project's clocks on every change). Dragging a peak on the timeline moves
// it. Every edit is one undoable command through the project (Ctrl+Z).

#include <QObject>
#include <QString>
#include <memory>
#include <optional>

#include "app/project/project_bound_session.h"
#include "core/sync/sync_session.h"

namespace s4d::ui {
class SyncPanel;
}

namespace s4d::app {

class MainWindow;

class SyncController : public QObject {
  Q_OBJECT
 public:
  explicit SyncController(MainWindow* window);
  ~SyncController() override;

  // Each returns false (with the reason in the panel's status) when it cannot run: no
  // sequence or project, nothing selected, a detection already running.
  bool detectSuggestions();
  void cancelDetection();
  bool acceptAll();
  bool confirm(const QString& id);
  bool markAtPlayhead();  // on the stream of the timeline's selected lane
  bool remove(const QString& id);
  bool fitClocks();
  // A peak of a "peaks.<stream>" lane dragged to master time `masterTime`.
  bool onPeakDragged(const QString& laneId, int index, double masterTime);

  ui::SyncPanel* panel() const { return panel_; }
  sync::SyncSession* session() const { return session_.get(); }
  // The fit of the stored peaks as last refreshed (residuals shown in the panel).
  const sync::SessionFit& currentFit() const { return fit_; }
  bool detecting() const { return detectJob_ != 0; }

 signals:
  void suggestionsReady(int count);
  void detectionFailed(const QString& message, bool cancelled);
  void clocksStored();

 private:
  void onSequenceOpened();
  void refresh();
  void setStatus(const QString& text);
  std::optional<sync::PeakStream> selectedLaneStream() const;
  double toStreamTime(sync::PeakStream stream, double masterTime) const;
  bool ready(const QString& what);

  MainWindow* window_;
  ui::SyncPanel* panel_;
  ProjectBoundSession<sync::SyncSession> session_;
  sync::SessionFit fit_;
  int detectJob_ = 0;
};

}  // namespace s4d::app
