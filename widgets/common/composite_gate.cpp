#include "widgets/common/composite_gate.h"

#include <QCoreApplication>
#include <QEvent>
#include <QTimer>

namespace s4d::ui {

CompositeGate::CompositeGate(QWidget* window)
    : QObject(window), window_(window), deadline_(new QTimer(this)) {
  deadline_->setSingleShot(true);
  connect(deadline_, &QTimer::timeout, this, &CompositeGate::release);
  window->installEventFilter(this);
}

void CompositeGate::setEnabled(bool enabled) {
  enabled_ = enabled;
  if (!enabled_) release();
}

void CompositeGate::hold(int deadlineMs) {
  if (held_ || !enabled_) return;
  held_ = true;
  deadline_->start(deadlineMs);
}

void CompositeGate::release() {
  if (!held_) return;
  held_ = false;
  deadline_->stop();
  if (!owed_ || !window_) return;
  // Qt posts one update request and waits for it to be delivered before it posts another:
  // the deferred one was swallowed, so post its replacement. It composes even if the next
  // step holds again before it arrives, so a steady stream of steps (a scrub) still shows a
  // frame at least once per deadline.
  composeNext_ = true;
  QCoreApplication::postEvent(window_, new QEvent(QEvent::UpdateRequest), Qt::LowEventPriority);
}

bool CompositeGate::eventFilter(QObject* watched, QEvent* event) {
  if (watched != window_ || event->type() != QEvent::UpdateRequest) return false;
  if (held_ && !composeNext_) {
    owed_ = true;
    ++deferred_;
    return true;  // the dirty regions stay marked: the owed composite paints them all
  }
  composeNext_ = owed_ = false;
  ++composites_;
  return false;
}

}  // namespace s4d::ui
