#include "widgets/common/composite_gate.h"

#include <QCoreApplication>
#include <QEvent>
#include <QTimer>

namespace s4d::ui {

CompositeGate::CompositeGate(QWidget* window)
    : QObject(window), window_(window), deadline_(new QTimer(this)) {
  deadline_->setSingleShot(true);
  connect(deadline_, &QTimer::timeout, this, &CompositeGate::release);
  gated_.push_back({window});
  window->installEventFilter(this);
}

void CompositeGate::addNativeChild(QWidget* child) {
  if (!child) return;
  gated_.push_back({child});
  child->installEventFilter(this);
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
  for (Gated& g : gated_) {
    if (!g.owed || !g.widget) continue;
    // Qt posts one update request and waits for it to be delivered before it posts another:
    // the deferred one was swallowed, so post its replacement. It composes even if the next
    // step holds again before it arrives, so a steady stream of steps (a scrub) still shows
    // a frame at least once per deadline.
    g.composeNext = true;
    QCoreApplication::postEvent(g.widget, new QEvent(QEvent::UpdateRequest), Qt::LowEventPriority);
  }
}

bool CompositeGate::eventFilter(QObject* watched, QEvent* event) {
  if (event->type() != QEvent::UpdateRequest) return false;
  for (std::size_t i = 0; i < gated_.size(); ++i) {
    Gated& g = gated_[i];
    if (g.widget != watched) continue;
    if (held_ && !g.composeNext) {
      g.owed = true;
      if (i == 0) ++deferred_;
      return true;  // the dirty regions stay marked: the owed composite paints them all
    }
    g.composeNext = g.owed = false;
    if (i == 0) ++composites_;
    return false;
  }
  return false;
}

}  // namespace s4d::ui
