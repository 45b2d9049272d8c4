#pragma once
// Status-bar indicator of background jobs: the current job's title, a progress bar and a
// cancel button; hidden when nothing runs.

#include <QWidget>

class QLabel;
class QProgressBar;
class QToolButton;

namespace s4d::app {

class JobRunner;

class JobStatusWidget : public QWidget {
  Q_OBJECT
 public:
  explicit JobStatusWidget(JobRunner* runner, QWidget* parent = nullptr);

 private:
  void refresh();

  JobRunner* runner_;
  QLabel* label_;
  QProgressBar* bar_;
  QToolButton* cancel_;
  int current_ = -1;
  QString currentTitle_;
};

}  // namespace s4d::app
