#pragma once
// Review > Evaluate against ground truth (Ctrl+Shift+E) or against a chosen file: compares
// the sequence's current motion (accepted fits, IMU elsewhere; read from a snapshot of the
// open project) with the reference on a worker, exactly as `--headless eval` does (same
// body model, pairing, alignment none, RPE delta 1). Shows per-frame MPJPE / PA-MPJPE /
// G-MPJPE and pelvis ATE curves on the plot panel (master time, sharing the timeline), the
// performer's trajectory coloured by G-MPJPE with its colour bar, and the statistics in the
// Evaluation dock.

#include <QList>
#include <QObject>
#include <QString>
#include <memory>
#include <vector>

#include "core/eval/trajectory_alignment.h"
#include "core/export/motion_eval.h"

class QAction;

namespace s4d::ui {
class MetricsTablePanel;
}

namespace s4d::app {

class MainWindow;

class EvaluationController : public QObject {
  Q_OBJECT
 public:
  explicit EvaluationController(MainWindow* window);

  QList<QAction*> actions() const { return actions_; }
  // Starts an evaluation against "ground_truth" or a reference file (npz / labels pkl);
  // returns the job id, or 0 when there is nothing to evaluate (the reason is reported).
  int evaluate(const QString& reference,
               eval::TrajectoryAlignment alignment = eval::TrajectoryAlignment::None);
  const MotionEvalResult* result() const { return result_.get(); }
  ui::MetricsTablePanel* summaryPanel() const { return panel_; }
  // Master time of each paired frame of the result (the plots' x values).
  const std::vector<double>& frameTimes() const { return times_; }
  void clear();
  // Error boxes are not shown when false (tests).
  void setShowErrors(bool show) { showErrors_ = show; }

 signals:
  void evaluated();
  void evaluationFailed(const QString& message);

 private:
  void chooseReferenceFile();
  void show(std::shared_ptr<const MotionEvalResult> result, const QString& caption);
  void colourTrajectory();
  void fail(const QString& message);

  MainWindow* window_;
  QList<QAction*> actions_;
  ui::MetricsTablePanel* panel_;
  std::shared_ptr<const MotionEvalResult> result_;
  std::vector<double> times_;
  std::vector<int> lidarFrames_;  // per paired frame, -1 when the id is no LiDAR frame
  int job_ = 0;
  bool showErrors_ = true;
};

}  // namespace s4d::app
