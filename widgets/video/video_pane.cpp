#include "widgets/video/video_pane.h"

#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include "widgets/video/overlay_painter.h"

namespace s4d::ui {

VideoPane::VideoPane(QWidget* parent) : QWidget(parent) {
  setMouseTracking(true);
  setObjectName("videoPane");
  setMinimumSize(160, 90);
  message_ = tr("No video");
}

void VideoPane::setFrame(int index, QImage image) {
  const bool sizeChanged = image.size() != image_.size();
  index_ = index;
  image_ = std::move(image);
  message_.clear();
  if (sizeChanged) fit();
  update();
}

void VideoPane::setOverlay(std::shared_ptr<const overlay::FrameOverlay> overlay) {
  overlay_ = std::move(overlay);
  update();
}

void VideoPane::setMessage(const QString& message) {
  message_ = message;
  update();
}

void VideoPane::clear() {
  image_ = QImage();
  index_ = -1;
  message_ = tr("No video");
  update();
}

void VideoPane::fit() {
  zoom_ = 1.0;
  offset_ = QPointF();
  update();
}

QRectF VideoPane::imageRect() const {
  if (image_.isNull()) return {};
  const double s = std::min(width() / double(image_.width()), height() / double(image_.height())) * zoom_;
  const QSizeF size(image_.width() * s, image_.height() * s);
  const QPointF topLeft((width() - size.width()) / 2 + offset_.x(), (height() - size.height()) / 2 + offset_.y());
  return {topLeft, size};
}

QPointF VideoPane::imagePointAt(QPointF pos) const {
  const QRectF r = imageRect();
  if (r.isEmpty()) return {-1, -1};
  return {(pos.x() - r.left()) / r.width() * image_.width(), (pos.y() - r.top()) / r.height() * image_.height()};
}

void VideoPane::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(18, 18, 20));
  if (!image_.isNull()) {
    p.setRenderHint(QPainter::SmoothPixmapTransform, zoom_ < 2.0);
    const QRectF r = imageRect();
    p.drawImage(r, image_);
    if (overlayShown()) {
      p.save();
      p.setClipRect(r);
      p.translate(r.topLeft());
      const double scale = r.width() / image_.width();
      p.scale(scale, scale);
      OverlayPaintOptions options;
      options.pixelScale = scale;
      paintOverlay(p, *overlay_, options);
      p.restore();
    }
    p.setPen(QColor(230, 230, 230));
    p.drawText(QRectF(6, 4, 300, 18), Qt::AlignLeft, tr("frame %1").arg(index_));
    if (hoverPixel_.x() >= 0) {  // pixel readout
      const QString text = tr("(%1, %2)  rgb %3 %4 %5")
                               .arg(hoverPixel_.x(), 0, 'f', 1)
                               .arg(hoverPixel_.y(), 0, 'f', 1)
                               .arg(hoverColour_.red())
                               .arg(hoverColour_.green())
                               .arg(hoverColour_.blue());
      const QRectF box(6, height() - 22, 260, 18);
      p.fillRect(box, QColor(0, 0, 0, 150));
      p.drawText(box.adjusted(4, 0, 0, 0), Qt::AlignLeft | Qt::AlignVCenter, text);
    }
  }
  if (!message_.isEmpty()) {
    p.setPen(QColor(200, 200, 200));
    p.drawText(rect(), Qt::AlignCenter | Qt::TextWordWrap, message_);
  }
}

void VideoPane::wheelEvent(QWheelEvent* e) {
  if (image_.isNull()) return;
  const QPointF before = imagePointAt(e->position());
  zoom_ = std::clamp(zoom_ * std::pow(1.25, e->angleDelta().y() / 120.0), 1.0, 32.0);
  // Keep the pixel under the cursor where it was.
  const QRectF r = imageRect();
  const QPointF after(r.left() + before.x() / image_.width() * r.width(), r.top() + before.y() / image_.height() * r.height());
  offset_ += e->position() - after;
  update();
  e->accept();
}

void VideoPane::mousePressEvent(QMouseEvent* e) {
  if (e->button() == Qt::LeftButton || e->button() == Qt::MiddleButton) {
    dragging_ = true;
    pressPos_ = lastPos_ = e->position();
  }
}

void VideoPane::mouseMoveEvent(QMouseEvent* e) {
  if (dragging_ && zoom_ > 1.0) {
    offset_ += e->position() - lastPos_;
    lastPos_ = e->position();
    update();
  }
  const QPointF px = imagePointAt(e->position());
  if (!image_.isNull() && px.x() >= 0 && px.y() >= 0 && px.x() < image_.width() && px.y() < image_.height()) {
    hoverPixel_ = px;
    hoverColour_ = image_.pixelColor(static_cast<int>(px.x()), static_cast<int>(px.y()));
    emit pixelHovered(px, hoverColour_);
    update();
  } else if (hoverPixel_.x() >= 0) {
    hoverPixel_ = {-1, -1};
    update();
  }
}

void VideoPane::mouseReleaseEvent(QMouseEvent* e) {
  if (dragging_ && (e->position() - pressPos_).manhattanLength() < 4 && e->button() == Qt::LeftButton) {
    const QPointF px = imagePointAt(e->position());
    if (!image_.isNull() && px.x() >= 0 && px.y() >= 0 && px.x() < image_.width() && px.y() < image_.height())
    {
      emit pixelClicked(px);
      emit pixelPicked(px.x(), px.y());
    }
  }
  dragging_ = false;
}

void VideoPane::mouseDoubleClickEvent(QMouseEvent*) { fit(); }
void VideoPane::resizeEvent(QResizeEvent*) { update(); }

}  // namespace s4d::ui
