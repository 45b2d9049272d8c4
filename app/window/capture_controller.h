#pragma once
// The Capture menu: the raw-capture steps inside the studio, each on the job runner
// (progress in the status bar, Esc cancels, errors name the file), through the same core
// functions as the headless commands (core/pipeline/capture_steps.h, core/mapping):
//   Build scene map (Ctrl+Shift+M): voxel map and optional mesh next to the sequence; the
//     sequence is reopened so the scene layer shows the new map.
//   Check trajectory (Ctrl+Shift+T): flagged frames become review items and traj.refined
//     proposals in the project, one undoable step (the timeline's review lane shows them).
//   Detect people (Ctrl+Shift+P): HOG boxes as <seq>_detections_hog_mot.txt, where the
//     tracker (Tracks > Ctrl+T) finds them once the sequence is reopened.
//   Convert BVH to SMPL (Ctrl+Shift+B): mocap_data/<bvh stem>.npz, the IMU motion.
//   Write labels (Ctrl+Shift+L): <seq>_labels.pkl from the npz, the trajectory (accepted
//     refined poses in place) and the project's IMU clock and R_WI (capture_labels.h), so the
//     sync, fit and export run on the raw capture; written again after the sync / R_WI.
//   Accept refined poses (Ctrl+Shift+A): the proposals in the loop range (or all frames),
//     one undoable step; the sensor trajectory layer shows the refined trajectory.
// When a sequence opens, what a raw capture still lacks is listed in the inspector.

#include <QObject>
#include <QString>
#include <QStringList>
#include <functional>

#include "core/mapping/trajectory_check.h"

namespace s4d::app {

class MainWindow;

struct CaptureMapSettings {
  double voxel = 0.05;      // metres: map voxel
  bool mesh = true;         // also the TSDF mesh (PLY)
  double meshVoxel = 0.08;  // metres: TSDF voxel
  int frameStride = 1;      // use every k-th frame
};

class CaptureController : public QObject {
  Q_OBJECT
 public:
  explicit CaptureController(MainWindow* window);

  // Each starts a job and returns its id, or 0 when refused (no sequence, no project, a
  // missing input, an existing output the user did not agree to overwrite); the reason is
  // shown and emitted as stepFailed.
  int buildSceneMap(const CaptureMapSettings& settings);
  int checkTrajectory(const mapping::TrajectoryCheckOptions& options = {});
  int detectPeople(int stride = 5);
  int convertBvh();
  int writeLabels();
  // Accepts the traj.refined proposals of frames first..last (one undoable step). Returns the
  // number accepted (0: none there; the status says so).
  int acceptRefined(int first, int last);
  // The playback loop range when set, else every frame.
  int acceptRefinedInLoop();
  void cancelRunning();

  // Asked before an output file is replaced; the default asks with a message box.
  void setConfirmOverwrite(std::function<bool(const QString& file)> confirm) {
    confirm_ = std::move(confirm);
  }
  // Message boxes (errors, the map settings dialog) are not shown when false (tests).
  void setInteractive(bool interactive) { interactive_ = interactive; }
  // What the open sequence still lacks and the step that makes it (one line each).
  const QStringList& hints() const { return hints_; }
  int runningJob() const { return running_; }

 signals:
  // `step` is map | trajcheck | detect | bvh | labels | accept.
  void stepFinished(const QString& step, const QString& message);
  void stepFailed(const QString& step, const QString& message, bool cancelled);

 private:
  void showMapDialog();
  void onSequenceOpened();
  void refreshTrajectoryLayer();
  bool refuse(const QString& step, const QString& message);
  bool mayWrite(const QString& file);
  int submit(const QString& step, const QString& title, std::function<void(JobContext&)> work,
             std::function<QString()> done, bool reopen);
  void reopenKeepingFrame();

  MainWindow* window_;
  QStringList hints_;
  std::function<bool(const QString&)> confirm_;
  bool interactive_ = true;
  int running_ = 0;
  QMetaObject::Connection projectConnection_;
};

}  // namespace s4d::app
