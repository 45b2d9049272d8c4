#pragma once
// Holds back a top-level window's composites while a frame's pieces are on their way. Every
// pane that changes asks Qt for an update at its own moment (the timeline and plots at once,
// the 3D view when its cloud is in, the video pane when its frame is decoded), and each ask
// that finds the event loop idle composes the whole window: on software GL that is tens of
// ms each. While held, the window's update requests are deferred (the dirty regions keep
// accumulating); release() or the deadline composes once with every piece in.

#include <QObject>
#include <QPointer>
#include <QWidget>
#include <vector>

class QTimer;

namespace s4d::ui {

class CompositeGate : public QObject {
  Q_OBJECT
 public:
  // `window` must be a top-level widget; the gate is its child (goes with it).
  explicit CompositeGate(QWidget* window);

  // Defers the window's composites until release(), or `deadlineMs` after the first hold,
  // whichever comes first, so a slow piece never freezes the other panes for longer.
  // Holding again while held keeps the first deadline.
  void hold(int deadlineMs);
  void release();
  bool held() const { return held_; }
  // A disabled gate never holds (hold() does nothing): every update composes as it comes.
  void setEnabled(bool enabled);
  bool enabled() const { return enabled_; }
  // A native child window (the 3D view's X window) is painted by update requests of its own,
  // outside the window's composites: gate those too, so it shows its frame with the rest.
  void addNativeChild(QWidget* child);

  // Composites let through / update requests deferred since construction (tests, profile).
  long composites() const { return composites_; }
  long deferred() const { return deferred_; }

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  struct Gated {
    QPointer<QWidget> widget;
    bool owed = false;         // a request was deferred: the widget owes a composite
    bool composeNext = false;  // released with one owed: the next request composes, held or not
  };
  QPointer<QWidget> window_;
  std::vector<Gated> gated_;  // the window first, then its native children
  QTimer* deadline_ = nullptr;
  bool held_ = false, enabled_ = true;
  long composites_ = 0, deferred_ = 0;
};

}  // namespace s4d::ui
