#include "widgets/timeline/timeline_widget.h"

#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

namespace s4d::ui {
namespace {
constexpr int kLabelWidth = 96;
constexpr int kRulerHeight = 20;
constexpr int kLaneHeight = 22;
}  // namespace

TimelineWidget::TimelineWidget(QWidget* parent) : QWidget(parent) {
  setMinimumHeight(kRulerHeight + 2 * kLaneHeight);
  setFocusPolicy(Qt::ClickFocus);
  setMouseTracking(false);
  setObjectName("timeline");
}

void TimelineWidget::setLanes(std::vector<TimelineLane> lanes) {
  lanes_ = std::move(lanes);
  selectedLane_ = std::clamp(selectedLane_, 0, std::max(0, static_cast<int>(lanes_.size()) - 1));
  dragLane_ = dragIndex_ = -1;
  const int n = static_cast<int>(lanes_.size());
  setMinimumHeight(static_cast<int>(n >= 2 ? laneTop(n) : kRulerHeight + 2 * kLaneHeight));
  update();
}

int TimelineWidget::laneIndex(const QString& id) const {
  for (int i = 0; i < static_cast<int>(lanes_.size()); ++i)
    if (lanes_[static_cast<std::size_t>(i)].id == id) return i;
  return -1;
}

std::optional<double> TimelineWidget::adjacentItemTime(int lane, double time, int direction) const {
  if (lane < 0 || lane >= static_cast<int>(lanes_.size())) return std::nullopt;
  const TimelineLane& l = lanes_[static_cast<std::size_t>(lane)];
  constexpr double eps = 1e-6;
  std::optional<double> best;
  auto consider = [&](double t) {
    if (direction > 0 ? t <= time + eps : t >= time - eps) return;
    if (!best || (direction > 0 ? t < *best : t > *best)) best = t;
  };
  if (direction > 0) {
    const auto it = std::upper_bound(l.instants.begin(), l.instants.end(), time + eps);
    if (it != l.instants.end()) consider(*it);
  } else {
    const auto it = std::lower_bound(l.instants.begin(), l.instants.end(), time - eps);
    if (it != l.instants.begin()) consider(*std::prev(it));
  }
  for (const auto& s : l.spans) {
    consider(s.begin);
    consider(s.end);
  }
  return best;
}

void TimelineWidget::setLoopRange(double begin, double end) {
  loopBegin_ = begin;
  loopEnd_ = end;
  update();
}

void TimelineWidget::viewChanged() {
  emit visibleRangeChanged(viewBegin_, viewEnd_);
  update();
}

void TimelineWidget::setExtent(double begin, double end) {
  extentBegin_ = begin;
  extentEnd_ = end > begin ? end : begin + 1.0;
  showAll();
}

void TimelineWidget::showAll() {
  viewBegin_ = extentBegin_;
  viewEnd_ = extentEnd_;
  viewChanged();
}

void TimelineWidget::setPlayheadTime(double time) {
  playhead_ = time;
  // Keep the playhead in view while playing or stepping.
  const double span = viewEnd_ - viewBegin_;
  if (time < viewBegin_ || time > viewEnd_) {
    viewBegin_ = time - 0.1 * span;
    viewEnd_ = viewBegin_ + span;
    clampView();
    viewChanged();
  }
  update();
}

void TimelineWidget::setSelectedLane(int lane) {
  if (lane < 0 || lane >= static_cast<int>(lanes_.size()) || lane == selectedLane_) return;
  selectedLane_ = lane;
  emit selectedLaneChanged(lane);
  update();
}

double TimelineWidget::timeAtX(double x) const {
  const double w = std::max(1, width() - kLabelWidth);
  return viewBegin_ + (x - kLabelWidth) / w * (viewEnd_ - viewBegin_);
}

double TimelineWidget::xAtTime(double t) const {
  const double w = std::max(1, width() - kLabelWidth);
  return kLabelWidth + (t - viewBegin_) / (viewEnd_ - viewBegin_) * w;
}

void TimelineWidget::zoomBy(double factor, double anchor) {
  const double full = extentEnd_ - extentBegin_;
  double span = std::clamp((viewEnd_ - viewBegin_) * factor, 0.05, full);
  const double frac = (anchor - viewBegin_) / (viewEnd_ - viewBegin_);
  viewBegin_ = anchor - frac * span;
  viewEnd_ = viewBegin_ + span;
  clampView();
  viewChanged();
}

void TimelineWidget::panBy(double seconds) {
  viewBegin_ += seconds;
  viewEnd_ += seconds;
  clampView();
  viewChanged();
}

void TimelineWidget::clampView() {
  const double span = viewEnd_ - viewBegin_;
  if (viewBegin_ < extentBegin_) viewBegin_ = extentBegin_;
  if (viewBegin_ + span > extentEnd_) viewBegin_ = std::max(extentBegin_, extentEnd_ - span);
  viewEnd_ = viewBegin_ + span;
}

double TimelineWidget::laneHeight(int lane) const {
  const int rows = lanes_[static_cast<std::size_t>(lane)].rows;
  return rows <= 1 ? kLaneHeight : std::max(kLaneHeight, 8 + 5 * rows);  // 5 px per track bar
}

double TimelineWidget::laneTop(int lane) const {
  double top = kRulerHeight;
  for (int i = 0; i < lane && i < static_cast<int>(lanes_.size()); ++i) top += laneHeight(i);
  return top;
}

int TimelineWidget::laneAtY(double y) const {
  if (y < kRulerHeight) return -1;
  for (int i = 0; i < static_cast<int>(lanes_.size()); ++i)
    if (y < laneTop(i) + laneHeight(i)) return i;
  return -1;
}

int TimelineWidget::instantNear(int lane, double x) const {
  if (lane < 0) return -1;
  const auto& in = lanes_[static_cast<std::size_t>(lane)].instants;
  int best = -1;
  double bestDx = 5.0;  // pixels
  for (int i = 0; i < static_cast<int>(in.size()); ++i) {
    const double dx = std::abs(xAtTime(in[static_cast<std::size_t>(i)]) - x);
    if (dx <= bestDx) best = i, bestDx = dx;
  }
  return best;
}

void TimelineWidget::paintRuler(QPainter& p) {
  p.fillRect(QRect(0, 0, width(), kRulerHeight), QColor(40, 42, 48));
  const double span = viewEnd_ - viewBegin_;
  // A tick step of 1, 2 or 5 x 10^k seconds giving about 80 px between labels.
  const double target = span * 80.0 / std::max(1, width() - kLabelWidth);
  double step = std::pow(10.0, std::floor(std::log10(target)));
  if (target / step > 5) step *= 5;
  else if (target / step > 2) step *= 2;
  p.setPen(QColor(170, 170, 180));
  const double first = std::ceil((viewBegin_ - extentBegin_) / step) * step + extentBegin_;
  for (double t = first; t <= viewEnd_; t += step) {
    const double x = xAtTime(t);
    p.drawLine(QPointF(x, kRulerHeight - 6), QPointF(x, kRulerHeight));
    p.drawText(QPointF(x + 3, kRulerHeight - 7), QString::number(t - extentBegin_, 'f', step < 1 ? 2 : 0) + "s");
  }
}

void TimelineWidget::paintLane(QPainter& p, int i) {
  const TimelineLane& lane = lanes_[static_cast<std::size_t>(i)];
  const double top = laneTop(i);
  const double height = laneHeight(i);
  const QRectF row(kLabelWidth, top, width() - kLabelWidth, height);
  p.fillRect(QRectF(0, top, width(), height), i == selectedLane_ ? QColor(52, 56, 66) : (i % 2 ? QColor(34, 36, 41) : QColor(38, 40, 46)));
  p.setPen(QColor(200, 200, 210));
  p.drawText(QRectF(6, top, kLabelWidth - 8, kLaneHeight), Qt::AlignVCenter | Qt::AlignLeft, lane.name);
  for (const auto& s : lane.spans) {
    if (s.end < viewBegin_ || s.begin > viewEnd_) continue;
    const double x0 = std::max<double>(kLabelWidth, xAtTime(s.begin));
    const double x1 = std::min<double>(width(), xAtTime(s.end));
    const QColor c = s.colour.isValid() ? s.colour : lane.colour;
    if (lane.rows <= 1) {
      p.fillRect(QRectF(x0, top + 4, std::max(1.0, x1 - x0), height - 8), c);
      if (!s.label.isEmpty() && x1 - x0 > 40) {
        p.setPen(QColor(20, 20, 24));
        p.drawText(QRectF(x0 + 3, top, x1 - x0 - 3, height), Qt::AlignVCenter | Qt::AlignLeft, s.label);
      }
    } else {  // one thin bar per row; the highlighted one thicker
      const double y = top + 4 + 5 * s.row;
      p.fillRect(QRectF(x0, s.highlighted ? y - 1 : y, std::max(1.0, x1 - x0), s.highlighted ? 5 : 3), c);
    }
  }
  // Instants: draw every one when they are sparse, else a density strip (one mark per pixel).
  auto lo = std::lower_bound(lane.instants.begin(), lane.instants.end(), viewBegin_);
  auto hi = std::upper_bound(lane.instants.begin(), lane.instants.end(), viewEnd_);
  p.setPen(QPen(lane.colour, lane.draggable ? 3 : 1));
  int lastPixel = -1;
  for (auto it = lo; it != hi; ++it) {
    const int x = static_cast<int>(xAtTime(*it));
    if (x == lastPixel) continue;
    lastPixel = x;
    p.drawLine(x, static_cast<int>(top + 5), x, static_cast<int>(top + height - 5));
  }
  if (dragLane_ == i) {  // the peak being dragged, where it would go
    p.setPen(QPen(QColor(255, 255, 255), 3));
    const double x = xAtTime(dragTime_);
    p.drawLine(QPointF(x, top + 2), QPointF(x, top + height - 2));
  }
  p.setPen(QColor(25, 25, 28));
  p.drawLine(QPointF(kLabelWidth, row.bottom()), QPointF(width(), row.bottom()));
}

void TimelineWidget::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(30, 32, 36));
  paintRuler(p);
  for (int i = 0; i < static_cast<int>(lanes_.size()); ++i) paintLane(p, i);
  if (hasLoopRange()) {
    const double x0 = std::max<double>(kLabelWidth, xAtTime(loopBegin_));
    const double x1 = std::min<double>(width(), xAtTime(loopEnd_));
    if (x1 > x0) {
      p.fillRect(QRectF(x0, 0, x1 - x0, height()), QColor(250, 220, 90, 40));
      p.fillRect(QRectF(x0, 0, x1 - x0, 3), QColor(250, 220, 90));
    }
  }
  const double x = xAtTime(playhead_);
  if (x >= kLabelWidth) {
    p.setPen(QPen(QColor(240, 80, 60), 2));
    p.drawLine(QPointF(x, 0), QPointF(x, height()));
  }
}

void TimelineWidget::mousePressEvent(QMouseEvent* e) {
  if (e->button() == Qt::MiddleButton || (e->button() == Qt::LeftButton && e->modifiers() & Qt::AltModifier)) {
    panning_ = true;
    panAnchorX_ = e->position().x();
    return;
  }
  if (e->button() != Qt::LeftButton) return;
  const int lane = laneAtY(e->position().y());
  if (lane >= 0) setSelectedLane(lane);
  if (lane >= 0 && lanes_[static_cast<std::size_t>(lane)].draggable) {
    const int near = instantNear(lane, e->position().x());
    if (near >= 0) {
      dragLane_ = lane;
      dragIndex_ = near;
      dragTime_ = lanes_[static_cast<std::size_t>(lane)].instants[static_cast<std::size_t>(near)];
      update();
      return;
    }
  }
  if (lane >= 0 && e->position().x() >= kLabelWidth) {
    const auto& l = lanes_[static_cast<std::size_t>(lane)];
    const double t = timeAtX(e->position().x());
    // Span rows as paintEvent lays them out: 5 px bars from 4 px below the lane's top.
    const int row = l.rows <= 1 ? 0 : static_cast<int>((e->position().y() - laneTop(lane) - 4) / 5);
    for (std::size_t i = 0; i < l.spans.size(); ++i) {
      const auto& s = l.spans[i];
      if ((l.rows <= 1 || s.row == row) && t >= s.begin && t <= s.end) {
        emit spanClicked(lane, static_cast<int>(i));
        break;
      }
    }
  }
  if (e->position().x() >= kLabelWidth) {
    scrubbing_ = true;
    emit scrubbed(std::clamp(timeAtX(e->position().x()), extentBegin_, extentEnd_));
  }
}

void TimelineWidget::mouseMoveEvent(QMouseEvent* e) {
  if (panning_) {
    const double dx = e->position().x() - panAnchorX_;
    panAnchorX_ = e->position().x();
    panBy(-dx / std::max(1, width() - kLabelWidth) * (viewEnd_ - viewBegin_));
  } else if (dragLane_ >= 0) {
    dragTime_ = std::clamp(timeAtX(e->position().x()), extentBegin_, extentEnd_);
    update();
  } else if (scrubbing_) {
    emit scrubbed(std::clamp(timeAtX(e->position().x()), extentBegin_, extentEnd_));
  }
}

void TimelineWidget::mouseReleaseEvent(QMouseEvent*) {
  scrubbing_ = false;
  panning_ = false;
  if (dragLane_ >= 0) {
    const TimelineLane& lane = lanes_[static_cast<std::size_t>(dragLane_)];
    const bool moved = lane.instants[static_cast<std::size_t>(dragIndex_)] != dragTime_;
    const QString id = lane.id;
    const int index = dragIndex_;
    dragLane_ = dragIndex_ = -1;
    update();
    if (moved) emit instantDragged(id, index, dragTime_);
  }
}

void TimelineWidget::wheelEvent(QWheelEvent* e) {
  const double steps = e->angleDelta().y() / 120.0;
  if (e->modifiers() & Qt::ShiftModifier) {
    panBy(-steps * 0.1 * (viewEnd_ - viewBegin_));
  } else {
    zoomBy(std::pow(0.8, steps), timeAtX(e->position().x()));
  }
  e->accept();
}

}  // namespace s4d::ui
