#pragma once
// The timeline along the bottom of the studio: one lane per stream, a playhead, zoom
// (mouse wheel, around the cursor) and pan (middle drag or Shift+wheel). Clicking or
// dragging in the lanes scrubs: it emits scrubbed(time) and the playback controller decides
// which frame that is.

#include <QWidget>
#include <optional>
#include <vector>

#include "widgets/timeline/timeline_lane.h"

namespace s4d::ui {

class TimelineWidget : public QWidget {
  Q_OBJECT
 public:
  explicit TimelineWidget(QWidget* parent = nullptr);

  void setLanes(std::vector<TimelineLane> lanes);
  const std::vector<TimelineLane>& lanes() const { return lanes_; }
  // The whole extent of the sequence; resets the view to show all of it.
  void setExtent(double begin, double end);
  void setPlayheadTime(double time);
  double playheadTime() const { return playhead_; }

  double visibleBegin() const { return viewBegin_; }
  double visibleEnd() const { return viewEnd_; }
  void zoomBy(double factor, double anchorTime);
  void panBy(double seconds);
  void showAll();

  int selectedLane() const { return selectedLane_; }
  void setSelectedLane(int lane);
  int laneIndex(const QString& id) const;  // -1 when no lane has that id

  // The next (direction > 0) or previous item of a lane strictly after / before `time`:
  // instants, and the begin and end of spans (keyframes, peaks, segments, track ends).
  std::optional<double> adjacentItemTime(int lane, double time, int direction) const;

  // Shaded range played in a loop; begin > end clears it.
  void setLoopRange(double begin, double end);
  bool hasLoopRange() const { return loopBegin_ <= loopEnd_; }

  // Pixel <-> time mapping inside the lane area (public for tests).
  double timeAtX(double x) const;
  double xAtTime(double t) const;

  QSize sizeHint() const override { return {800, 140}; }

 signals:
  void scrubbed(double time);
  void selectedLaneChanged(int lane);
  // An instant of a draggable lane was dragged to a new time (persisting it is the owner's job).
  void instantDragged(const QString& laneId, int index, double newTime);
  // A click landed on span `span` of lane `lane` (e.g. a track's bar: select that track).
  void spanClicked(int lane, int span);
  void visibleRangeChanged(double begin, double end);

 protected:
  void paintEvent(QPaintEvent*) override;
  void mousePressEvent(QMouseEvent*) override;
  void mouseMoveEvent(QMouseEvent*) override;
  void mouseReleaseEvent(QMouseEvent*) override;
  void wheelEvent(QWheelEvent*) override;

 private:
  int laneAtY(double y) const;
  void clampView();
  void viewChanged();
  double laneTop(int lane) const;
  double laneHeight(int lane) const;
  int instantNear(int lane, double x) const;  // index of an instant within a few pixels, or -1
  void paintRuler(class QPainter& p);
  void paintLane(class QPainter& p, int lane);

  std::vector<TimelineLane> lanes_;
  double extentBegin_ = 0, extentEnd_ = 1;
  double viewBegin_ = 0, viewEnd_ = 1;
  double playhead_ = 0;
  int selectedLane_ = 0;
  bool scrubbing_ = false;
  bool panning_ = false;
  double panAnchorX_ = 0;
  double loopBegin_ = 0, loopEnd_ = -1;
  int dragLane_ = -1, dragIndex_ = -1;
  double dragTime_ = 0;
};

}  // namespace s4d::ui
