#include "app/jobs/job_status_widget.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QToolButton>

#include "app/jobs/job_runner.h"

namespace s4d::app {

JobStatusWidget::JobStatusWidget(JobRunner* runner, QWidget* parent)
    : QWidget(parent), runner_(runner), label_(new QLabel(this)), bar_(new QProgressBar(this)),
      cancel_(new QToolButton(this)) {
  setObjectName("jobStatus");
  auto* l = new QHBoxLayout(this);
  l->setContentsMargins(0, 0, 0, 0);
  bar_->setRange(0, 1000);
  bar_->setMaximumWidth(180);
  bar_->setTextVisible(false);
  cancel_->setText(tr("Cancel"));
  cancel_->setToolTip(tr("Cancel the running job (Esc)"));
  l->addWidget(label_);
  l->addWidget(bar_);
  l->addWidget(cancel_);
  connect(cancel_, &QToolButton::clicked, this, [this] {
    if (current_ >= 0) runner_->cancel(current_);
  });
  connect(runner_, &JobRunner::jobQueued, this, [this](int id, const QString& title) {
    if (current_ < 0) {
      current_ = id;
      currentTitle_ = title;
      bar_->setValue(0);
    }
    refresh();
  });
  connect(runner_, &JobRunner::jobProgress, this, [this](int id, double f, const QString& stage) {
    if (id != current_) {
      current_ = id;
      currentTitle_ = stage;
    }
    bar_->setValue(static_cast<int>(f * 1000));
    label_->setText(stage.isEmpty() ? currentTitle_ : stage);
  });
  connect(runner_, &JobRunner::jobFinished, this, [this](int id, const QString&, bool, const QString&) {
    if (id == current_) current_ = -1;
    refresh();
  });
  refresh();
}

void JobStatusWidget::refresh() {
  const int n = runner_->activeCount();
  setVisible(n > 0);
  if (n > 0)
    label_->setText(n > 1 ? tr("%1 (+%2 queued)").arg(currentTitle_).arg(n - 1) : currentTitle_);
}

}  // namespace s4d::app
