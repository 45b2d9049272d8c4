#include "widgets/video/pair_marker_overlay.h"

#include <QEvent>
#include <QPainter>
#include <QPen>

#include "widgets/video/video_pane.h"

namespace s4d::ui {
namespace {

const QColor kPicked(60, 230, 120);
const QColor kOutlier(240, 70, 60);
const QColor kProjected(255, 220, 60);
const QColor kPending(80, 200, 255);

void drawCross(QPainter& p, QPointF c, double r) {
  p.drawLine(c + QPointF(-r, 0), c + QPointF(r, 0));
  p.drawLine(c + QPointF(0, -r), c + QPointF(0, r));
}

}  // namespace

PairMarkerOverlay::PairMarkerOverlay(VideoPane* pane) : QWidget(pane), pane_(pane) {
  setObjectName("pairMarkerOverlay");
  setAttribute(Qt::WA_TransparentForMouseEvents);
  setAttribute(Qt::WA_NoSystemBackground);
  setGeometry(pane->rect());
  pane->installEventFilter(this);  // follow its size
  show();
}

bool PairMarkerOverlay::eventFilter(QObject* watched, QEvent* event) {
  if (watched == pane_ && event->type() == QEvent::Resize) setGeometry(pane_->rect());
  return QWidget::eventFilter(watched, event);
}

void PairMarkerOverlay::setMarkers(std::vector<PairMarker> markers) {
  markers_ = std::move(markers);
  update();
}

void PairMarkerOverlay::setPending(std::optional<QPointF> pixel, int videoFrame) {
  pending_ = pixel;
  pendingFrame_ = videoFrame;
  update();
}

QPointF PairMarkerOverlay::toWidget(QPointF imagePixel) const {
  if (!pane_) return imagePixel;
  // The pane's view is a scale and an offset: recover both from two widget points.
  const QPointF o = pane_->imagePointAt(QPointF(0, 0));
  const QPointF e = pane_->imagePointAt(QPointF(100, 100));
  const double sx = (e.x() - o.x()) / 100.0, sy = (e.y() - o.y()) / 100.0;
  if (!(sx > 0) || !(sy > 0)) return imagePixel;
  return QPointF((imagePixel.x() - o.x()) / sx, (imagePixel.y() - o.y()) / sy);
}

void PairMarkerOverlay::paintEvent(QPaintEvent*) {
  if (!pane_ || pane_->image().isNull()) return;
  const int frame = pane_->frameIndex();
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  for (const PairMarker& m : markers_) {
    const QPointF c = toWidget(m.pixel);
    const QColor colour = m.outlier ? kOutlier : kPicked;
    const bool here = m.videoFrame == frame;
    if (m.projected && here) {
      p.setPen(QPen(kProjected, 1.5));
      const QPointF q = toWidget(*m.projected);
      p.drawLine(c, q);
      p.drawEllipse(q, 2.5, 2.5);
    }
    p.setPen(QPen(colour, m.selected ? 3.0 : 1.8));
    if (here) {
      drawCross(p, c, m.selected ? 9 : 6);
    } else {
      p.setPen(QPen(colour, 1.0, Qt::DotLine));  // picked on another frame
      p.drawEllipse(c, 5, 5);
    }
    if (!m.label.isEmpty()) p.drawText(c + QPointF(6, -6), m.label);
  }
  if (pending_ && pendingFrame_ == frame) {
    p.setPen(QPen(kPending, 2.0));
    const QPointF c = toWidget(*pending_);
    p.drawEllipse(c, 8, 8);
    drawCross(p, c, 4);
  }
}

}  // namespace s4d::ui
