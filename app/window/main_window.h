#pragma once
// The studio's main window: it assembles the panes (3D view in the centre, video, timeline,
// inspector and log as docks), the menus from the action registry, and the controllers
// that do the work. Logic lives in the controllers and the core, not here.

#include <QMainWindow>
#include <filesystem>
#include <memory>

class QLabel;
class QMenu;

namespace s4d {
class Sequence;
}

namespace s4d::ui {
class ViewportWidget;
class VideoPane;
class TimelineWidget;
class InspectorPanel;
class PlaybackController;
class LogPanel;
class SteadyLabel;
}  // namespace s4d::ui

namespace s4d::app {

class ActionRegistry;
class JobRunner;
class ProjectSession;
class SequenceViewController;
class ReviewPanesController;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  // Opens a sequence folder on a worker; the panes fill when it is ready.
  void openSequence(const QString& folder);
  // Generates the built-in demo once (cached) and opens it.
  void openDemo();
  // Use this project file for the next sequence instead of <seq>/<seq>.s4dproj.
  void setProjectFileOverride(const QString& file) { projectOverride_ = file; }
  ProjectSession* project() const { return project_.get(); }

  ui::ViewportWidget* viewport() const { return viewport_; }
  ui::VideoPane* videoPane() const { return videoPane_; }
  ui::TimelineWidget* timeline() const { return timeline_; }
  ui::InspectorPanel* inspector() const { return inspector_; }
  ui::PlaybackController* playback() const { return playback_; }
  SequenceViewController* sequenceView() const { return sequenceView_; }
  ReviewPanesController* reviewPanes() const { return reviewPanes_; }
  ActionRegistry* actions() const { return actions_; }
  JobRunner* jobs() const { return jobs_; }

 signals:
  void sequenceOpened(const QString& folder);
  void sequenceFailed(const QString& message);

 protected:
  void closeEvent(QCloseEvent* event) override;

 private:
  void createPanes();
  void createActions();
  void createMenus();
  void showError(const QString& title, const QString& message);
  void rememberRecent(const QString& folder);
  void rebuildRecentMenu();
  void goToFrameDialog();
  void setProject(std::unique_ptr<ProjectSession> project, const QString& problem);
  void onProjectChanged();
  void jumpToBookmark(int direction);

  ui::ViewportWidget* viewport_ = nullptr;
  ui::VideoPane* videoPane_ = nullptr;
  ui::TimelineWidget* timeline_ = nullptr;
  ui::InspectorPanel* inspector_ = nullptr;
  ui::LogPanel* logPanel_ = nullptr;
  ui::PlaybackController* playback_ = nullptr;
  ActionRegistry* actions_ = nullptr;
  JobRunner* jobs_ = nullptr;
  SequenceViewController* sequenceView_ = nullptr;
  ReviewPanesController* reviewPanes_ = nullptr;
  QMenu* recentMenu_ = nullptr;
  ui::SteadyLabel* frameLabel_ = nullptr;  // changes every step: never relayouts the window
  QLabel* projectLabel_ = nullptr;
  std::unique_ptr<ProjectSession> project_;
  QString projectOverride_;
};

}  // namespace s4d::app
