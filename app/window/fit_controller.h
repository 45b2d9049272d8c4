#pragma once
// Fit > Fit segment (Ctrl+F): fits the timeline's loop range (or k frames from the
// playhead) on a worker through the job runner (progress bar, cancel); more requests queue
// and run one after the other. Each result is stored in the project as a pending fit (one
// undoable command), listed in the Fit dock with its state, errors and time; the selected
// fit is shown as the fitted body beside the IMU body (before / after) and its per-frame
// point-to-surface RMS, before and after, on the plot panel. Accept (Alt+A) and reject
// (Alt+X) are undoable. A fit whose inputs changed since (label file, scene map, the
// project's sync, calibration and human-point edits) is listed as stale; the project's
// human-point edits apply to the points a fit sees. New fits use the preset picked in the
// dock (built-in or a JSON file; remembered in the settings). This controller owns the
// fitted body of the 3D view: the accepted fits with the selected fit laid over them.

#include <QObject>
#include <QString>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "core/fit/fit_options.h"
#include "core/pipeline/fit_records.h"

namespace s4d::ui {
class FitPanel;
}

namespace s4d::app {

class MainWindow;

class FitController : public QObject {
  Q_OBJECT
 public:
  explicit FitController(MainWindow* window);
  ~FitController() override;

  // Queues a fit of LiDAR frames [firstFrame, lastFrame]. False when there is nothing to fit
  // (no sequence, project or IMU motion yet; the reason goes to the panel's status).
  bool fitFrames(int firstFrame, int lastFrame);
  // The loop range, else options().segmentFrames frames from the playhead.
  bool fitLoopRange();
  bool accept(const QString& key);
  bool reject(const QString& key);
  void cancelAll();
  // Shows this fit as the fitted body and its curves ("" = the accepted fits only).
  void preview(const QString& key);

  ui::FitPanel* panel() const { return panel_; }
  const std::vector<pipeline::FitSummary>& summaries() const { return summaries_; }
  bool isStale(const pipeline::FitSummary& s) const;
  int pendingRequests() const { return static_cast<int>(queue_.size()) + (runningJob_ ? 1 : 0); }
  // The options new fits use (tests shorten them).
  fit::FitOptions& options() { return options_; }
  // Uses a built-in preset name or a preset file for new fits and remembers the choice.
  // False (and the reason in the status) for a bad file or an unknown name.
  bool choosePreset(const QString& nameOrFile);
  QString preset() const { return preset_; }

 signals:
  void fitStored(const QString& key);
  void fitFailed(const QString& message);
  void summariesChanged();

 private:
  struct Request {
    int first = 0, last = 0;  // label rows (fit input frames)
    std::string fingerprint;
    std::vector<fit::HumanPointEdit> edits;  // the project's, when the fit was asked for
    std::string projectFile;                 // names the project in errors of the edits
  };
  struct InputCache;
  void onSequenceOpened();
  void refresh();
  void startNext();
  void showPreview();
  void showCurves(const pipeline::FitSummary* s);
  void setStatus(const QString& text);
  void loadPresetFile();

  MainWindow* window_;
  ui::FitPanel* panel_;
  std::deque<Request> queue_;
  int runningJob_ = 0;
  Request running_;
  std::shared_ptr<InputCache> cache_;
  std::vector<pipeline::FitSummary> summaries_;
  std::string currentFingerprint_;
  QString previewKey_;
  QMetaObject::Connection projectConnection_;
  fit::FitOptions options_;
  QString preset_ = "default";
  std::string shownSignature_;  // what the fitted body shows now (skips needless re-reads)
};

}  // namespace s4d::app
