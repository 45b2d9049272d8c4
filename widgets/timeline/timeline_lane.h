#pragma once
// What one lane of the timeline shows: instants (frames, peaks) and spans (track presence,
// segments), all in master time (seconds on the LiDAR clock).

#include <QColor>
#include <QString>
#include <vector>

namespace s4d::ui {

struct TimelineSpan {
  double begin = 0, end = 0;
  QColor colour;
  QString label;
  int row = 0;  // sub-row inside the lane (tracks: one thin bar per track ID)
  bool highlighted = false;  // drawn thicker, with its label (the performer's track)
};

struct TimelineLane {
  QString name;
  QColor colour = QColor(120, 170, 230);
  std::vector<double> instants;  // sorted
  std::vector<TimelineSpan> spans;
  int rows = 1;            // sub-rows of spans
  bool draggable = false;  // instants can be dragged (sync peaks): instantDragged on release
  QString id;              // stable name for code ("lidar", "video", "peaks.imu", ...)
};

}  // namespace s4d::ui
