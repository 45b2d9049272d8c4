#pragma once
// Small stacked plots over the sequence's master time, sharing the timeline's visible range
// and playhead: IMU foot heights, the performer's point count per frame, and any curve a
// feature adds later (evaluation errors). Drawn with QPainter; clicking scrubs.

#include <QColor>
#include <QString>
#include <QWidget>
#include <vector>

namespace s4d::ui {

struct PlotCurve {
  QString name;
  QColor colour;
  std::vector<double> times;   // master time, sorted
  std::vector<double> values;  // same length; NaN leaves a gap
};

struct Plot {
  QString id;     // "imu.feet", "performer.points", "eval.<name>"
  QString title;  // with the unit: "foot height (m)"
  std::vector<PlotCurve> curves;
};

class PlotPanel : public QWidget {
  Q_OBJECT
 public:
  explicit PlotPanel(QWidget* parent = nullptr);

  // Adds the plot, or replaces the one with the same id.
  void setPlot(Plot plot);
  void removePlot(const QString& id);
  void clear();
  // Adds one curve to a plot (created with `title` when missing); replaces a curve of the
  // same name. For evaluation error curves.
  void addCurve(const QString& plotId, const QString& title, PlotCurve curve);
  const std::vector<Plot>& plots() const { return plots_; }
  const Plot* plot(const QString& id) const;

  void setTimeRange(double begin, double end);
  double timeBegin() const { return begin_; }
  double timeEnd() const { return end_; }
  void setPlayheadTime(double time);
  double playheadTime() const { return playhead_; }
  // Left margin matches the timeline's lane labels, so the time axes line up.
  void setLabelWidth(int pixels);

  double xAtTime(double t) const;
  double timeAtX(double x) const;

  QSize sizeHint() const override { return {360, 240}; }

 signals:
  void scrubbed(double time);

 protected:
  void paintEvent(QPaintEvent*) override;
  void mousePressEvent(QMouseEvent*) override;
  void mouseMoveEvent(QMouseEvent*) override;

 private:
  void paintPlot(class QPainter& p, const Plot& plot, const QRectF& area);

  std::vector<Plot> plots_;
  double begin_ = 0, end_ = 1, playhead_ = 0;
  int labelWidth_ = 96;
};

}  // namespace s4d::ui
