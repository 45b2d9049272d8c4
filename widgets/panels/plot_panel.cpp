#include "widgets/panels/plot_panel.h"

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <cmath>
#include <limits>

namespace s4d::ui {

PlotPanel::PlotPanel(QWidget* parent) : QWidget(parent) {
  setObjectName("plotPanel");
  setMinimumHeight(80);
}

void PlotPanel::setPlot(Plot plot) {
  for (auto& p : plots_)
    if (p.id == plot.id) {
      p = std::move(plot);
      update();
      return;
    }
  plots_.push_back(std::move(plot));
  update();
}

void PlotPanel::removePlot(const QString& id) {
  std::erase_if(plots_, [&](const Plot& p) { return p.id == id; });
  update();
}

void PlotPanel::clear() {
  plots_.clear();
  update();
}

void PlotPanel::addCurve(const QString& plotId, const QString& title, PlotCurve curve) {
  for (auto& p : plots_)
    if (p.id == plotId) {
      std::erase_if(p.curves, [&](const PlotCurve& c) { return c.name == curve.name; });
      p.curves.push_back(std::move(curve));
      update();
      return;
    }
  setPlot(Plot{plotId, title, {std::move(curve)}});
}

const Plot* PlotPanel::plot(const QString& id) const {
  for (const auto& p : plots_)
    if (p.id == id) return &p;
  return nullptr;
}

void PlotPanel::setTimeRange(double begin, double end) {
  begin_ = begin;
  end_ = end > begin ? end : begin + 1;
  update();
}

void PlotPanel::setPlayheadTime(double time) {
  playhead_ = time;
  update();
}

void PlotPanel::setLabelWidth(int pixels) {
  labelWidth_ = pixels;
  update();
}

double PlotPanel::xAtTime(double t) const {
  return labelWidth_ + (t - begin_) / (end_ - begin_) * std::max(1, width() - labelWidth_);
}

double PlotPanel::timeAtX(double x) const {
  return begin_ + (x - labelWidth_) / std::max(1, width() - labelWidth_) * (end_ - begin_);
}

void PlotPanel::paintPlot(QPainter& p, const Plot& plot, const QRectF& area) {
  // The value range of what is visible, so zooming in on the timeline also zooms the values.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& c : plot.curves) {
    const auto first = std::lower_bound(c.times.begin(), c.times.end(), begin_);
    const auto last = std::upper_bound(c.times.begin(), c.times.end(), end_);
    for (auto it = first; it != last; ++it) {
      const double v = c.values[static_cast<std::size_t>(it - c.times.begin())];
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    }
  }
  p.setPen(QColor(200, 200, 210));
  p.drawText(QRectF(4, area.top(), labelWidth_ - 6, 16), Qt::AlignLeft | Qt::AlignTop, plot.title);
  if (!(hi >= lo)) return;
  if (hi - lo < 1e-9) hi = lo + 1;
  p.setPen(QColor(130, 130, 140));
  p.drawText(QRectF(4, area.top() + 16, labelWidth_ - 6, 14), Qt::AlignLeft,
             QString::number(hi, 'g', 3));
  p.drawText(QRectF(4, area.bottom() - 14, labelWidth_ - 6, 14), Qt::AlignLeft,
             QString::number(lo, 'g', 3));
  const double top = area.top() + 4, h = area.height() - 8;
  auto yOf = [&](double v) { return top + (hi - v) / (hi - lo) * h; };
  for (const auto& c : plot.curves) {
    // At most a few points per pixel: decimate by keeping each pixel column's min and max.
    QPainterPath path;
    bool open = false;
    int column = std::numeric_limits<int>::min();
    double cmin = 0, cmax = 0;
    auto flush = [&] {
      if (column == std::numeric_limits<int>::min()) return;
      if (!open)
        path.moveTo(column, yOf(cmin)), open = true;
      else
        path.lineTo(column, yOf(cmin));
      if (cmax != cmin) path.lineTo(column, yOf(cmax));
    };
    const auto first = std::lower_bound(c.times.begin(), c.times.end(), begin_);
    const auto startIt = first == c.times.begin() ? first : first - 1;
    const auto last = std::upper_bound(c.times.begin(), c.times.end(), end_);
    const auto endIt = last == c.times.end() ? last : last + 1;
    for (auto it = startIt; it != endIt; ++it) {
      const double v = c.values[static_cast<std::size_t>(it - c.times.begin())];
      if (!std::isfinite(v)) {
        flush();
        column = std::numeric_limits<int>::min();
        open = false;
        continue;
      }
      const int x = static_cast<int>(std::lround(xAtTime(*it)));
      if (x != column) {
        flush();
        column = x;
        cmin = cmax = v;
      } else {
        cmin = std::min(cmin, v), cmax = std::max(cmax, v);
      }
    }
    flush();
    p.setPen(QPen(c.colour, 1.3));
    p.setBrush(Qt::NoBrush);
    p.drawPath(path);
  }
}

void PlotPanel::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(30, 32, 36));
  if (plots_.empty()) {
    p.setPen(QColor(150, 150, 160));
    p.drawText(rect(), Qt::AlignCenter, tr("No plots for this sequence"));
    return;
  }
  const double h = double(height()) / plots_.size();
  p.setClipRect(rect());
  for (std::size_t i = 0; i < plots_.size(); ++i) {
    const QRectF area(0, i * h, width(), h);
    p.fillRect(area.adjusted(labelWidth_, 1, 0, -1),
               i % 2 ? QColor(36, 38, 44) : QColor(40, 42, 48));
    paintPlot(p, plots_[i], area);
  }
  const double x = xAtTime(playhead_);
  if (x >= labelWidth_) {
    p.setPen(QPen(QColor(240, 80, 60), 2));
    p.drawLine(QPointF(x, 0), QPointF(x, height()));
  }
}

void PlotPanel::mousePressEvent(QMouseEvent* e) {
  if (e->button() == Qt::LeftButton && e->position().x() >= labelWidth_)
    emit scrubbed(timeAtX(e->position().x()));
}

void PlotPanel::mouseMoveEvent(QMouseEvent* e) {
  if (e->buttons() & Qt::LeftButton && e->position().x() >= labelWidth_)
    emit scrubbed(timeAtX(e->position().x()));
}

}  // namespace s4d::ui
