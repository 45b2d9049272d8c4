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
};

struct TimelineLane {
  QString name;
  QColor colour = QColor(120, 170, 230);
  std::vector<double> instants;  // sorted
  std::vector<TimelineSpan> spans;
};

}  // namespace s4d::ui
