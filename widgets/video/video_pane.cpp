#include "widgets/video/video_pane.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include "widgets/video/overlay_painter.h"

namespace s4d::ui {

VideoPane::VideoPane(QWidget* parent) : QWidget(parent) {
  setMouseTracking(true);
  setFocusPolicy(Qt::ClickFocus);  // Escape reaches a box drag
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

ImageView VideoPane::imageView() const {
  return ImageView::fitted(QSizeF(size()), QSizeF(image_.size()), zoom_, offset_);
}

QPointF VideoPane::imagePointAt(QPointF pos) const {
  return imageView().toImage(pos);
}

QPointF VideoPane::widgetPointAt(QPointF pixel) const {
  return imageView().toWidget(pixel);
}

void VideoPane::setHighlightedTracks(std::vector<int> trackIds) {
  if (trackIds == highlighted_) return;
  highlighted_ = std::move(trackIds);
  update();
}

void VideoPane::setBoxEditingEnabled(bool on) {
  if (on == editing_) return;
  editing_ = on;
  if (!on) {
    cancelBoxDrag();
    setDrawMode(false);
    unsetCursor();
  }
  update();
}

void VideoPane::setEditableTrack(int trackId, bool performer, std::map<int, Box2d> boxesByFrame) {
  if (trackId != editTrack_ && boxDrag_.active() && boxDrag_.kind() == BoxDrag::Kind::kAdjust)
    cancelBoxDrag();
  editTrack_ = trackId;
  editPerformer_ = performer;
  editBoxes_ = std::move(boxesByFrame);
  update();
}

void VideoPane::setDrawMode(bool on) {
  if (on == drawMode_) return;
  drawMode_ = on;
  if (on)
    setCursor(Qt::CrossCursor);
  else
    unsetCursor();
  emit drawModeChanged(on);
}

void VideoPane::cancelBoxDrag() {
  if (!boxDrag_.active()) return;
  const bool drawing = boxDrag_.kind() == BoxDrag::Kind::kDraw;
  boxDrag_.cancel();
  if (drawing) setDrawMode(false);
  update();
}

const Box2d* VideoPane::editableBoxShown() const {
  if (!editing_ || editTrack_ < 0 || image_.isNull()) return nullptr;
  const auto it = editBoxes_.find(index_);
  return it == editBoxes_.end() ? nullptr : &it->second;
}

void VideoPane::paintEditableBox(QPainter& p, const ImageView& view) const {
  const bool dragging = boxDrag_.active() && boxDrag_.moved() && boxDrag_.frame() == index_;
  const Box2d* shown = dragging ? &boxDrag_.box() : editableBoxShown();
  if (!shown) return;
  const QRectF r(view.toWidget({shown->x1, shown->y1}), view.toWidget({shown->x2, shown->y2}));
  p.save();
  p.setRenderHint(QPainter::Antialiasing, true);
  QPen pen(dragging ? QColor(255, 220, 0) : QColor(255, 255, 255));
  pen.setWidthF(editPerformer_ ? 3.0 : 2.0);
  if (dragging) pen.setStyle(Qt::DashLine);
  p.setPen(pen);
  p.setBrush(Qt::NoBrush);
  p.drawRect(r);
  const int id = dragging ? boxDrag_.trackId() : editTrack_;
  const QString label = (id >= 0 ? QStringLiteral("#%1").arg(id) : tr("new track")) +
                        (editPerformer_ && id == editTrack_ ? tr(" performer") : QString());
  const QRectF text(r.left(), r.top() - 16, std::max(r.width(), 90.0), 15);
  p.fillRect(text, QColor(0, 0, 0, 160));
  p.drawText(text.adjusted(3, 0, 0, 0), Qt::AlignLeft | Qt::AlignVCenter, label);
  // Handles at the corners and edge midpoints: where a drag grabs.
  const double h = 3.5;
  p.setPen(QPen(QColor(0, 0, 0), 1));
  p.setBrush(pen.color());
  for (const QPointF& c : {r.topLeft(), r.topRight(), r.bottomLeft(), r.bottomRight(),
                           QPointF(r.center().x(), r.top()), QPointF(r.center().x(), r.bottom()),
                           QPointF(r.left(), r.center().y()), QPointF(r.right(), r.center().y())})
    p.drawRect(QRectF(c.x() - h, c.y() - h, 2 * h, 2 * h));
  p.restore();
}

void VideoPane::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(18, 18, 20));
  if (!image_.isNull()) {
    p.setRenderHint(QPainter::SmoothPixmapTransform, zoom_ < 2.0);
    const ImageView view = imageView();
    const QRectF r = view.rect;
    p.drawImage(r, image_);
    if (overlayShown()) {
      p.save();
      p.setClipRect(r);
      p.translate(r.topLeft());
      const double scale = r.width() / image_.width();
      p.scale(scale, scale);
      OverlayPaintOptions options;
      options.pixelScale = scale;
      options.highlightedTracks = highlighted_;
      if (editing_) options.hiddenTrack = editTrack_;  // drawn below from the project's boxes
      paintOverlay(p, *overlay_, options);
      p.restore();
    }
    if (editing_ && (overlayShown() || boxDrag_.active())) {
      p.save();
      p.setClipRect(r);
      paintEditableBox(p, view);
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
  offset_ += e->position() - imageView().toWidget(before);
  update();
  e->accept();
}

void VideoPane::mousePressEvent(QMouseEvent* e) {
  const QPointF pos = e->position();
  if (e->button() == Qt::LeftButton && editing_ && !image_.isNull()) {
    const ImageView view = imageView();
    const bool draw = drawMode_ || e->modifiers().testFlag(Qt::ShiftModifier);
    if (draw && view.containsImagePoint(view.toImage(pos))) {
      boxDrag_.beginDraw(editTrack_, index_, pos, view);
      pressPos_ = pos;
      return;
    }
    if (const Box2d* box = editableBoxShown()) {
      const BoxHandle handle = hitBox(*box, view, pos, dragOptions_);
      if (handle != BoxHandle::kNone) {
        boxDrag_.beginAdjust(editTrack_, index_, *box, handle, pos, view);
        pressPos_ = pos;
        return;
      }
    }
  }
  if (e->button() == Qt::LeftButton || e->button() == Qt::MiddleButton) {
    dragging_ = true;
    pressPos_ = lastPos_ = pos;
  }
}

void VideoPane::updateHoverCursor(QPointF pos) {
  if (!editing_ || boxDrag_.active() || dragging_) return;
  if (drawMode_) return setCursor(Qt::CrossCursor);
  const Box2d* box = editableBoxShown();
  const BoxHandle handle = box ? hitBox(*box, imageView(), pos, dragOptions_) : BoxHandle::kNone;
  if (handle == BoxHandle::kNone)
    unsetCursor();
  else
    setCursor(cursorForHandle(handle));
}

void VideoPane::mouseMoveEvent(QMouseEvent* e) {
  if (boxDrag_.active()) {
    if (boxDrag_.moveTo(e->position(), imageView(), dragOptions_)) update();
  } else if (dragging_ && zoom_ > 1.0) {
    offset_ += e->position() - lastPos_;
    lastPos_ = e->position();
    update();
  }
  updateHoverCursor(e->position());
  const QPointF px = imagePointAt(e->position());
  if (!image_.isNull() && px.x() >= 0 && px.y() >= 0 && px.x() < image_.width() &&
      px.y() < image_.height()) {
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
  bool click = dragging_ && (e->position() - pressPos_).manhattanLength() < 4;
  dragging_ = false;
  if (boxDrag_.active() && e->button() == Qt::LeftButton) {
    const BoxDrag done = boxDrag_;
    boxDrag_.cancel();
    update();
    if (done.moved()) {
      const Box2d& b = done.box();
      if (done.kind() == BoxDrag::Kind::kDraw) setDrawMode(false);
      if (b.width() >= dragOptions_.minSize && b.height() >= dragOptions_.minSize)
        emit boxEdited(done.trackId(), done.frame(), b);
      return;
    }
    click = true;  // a press on the box that did not move is still a click
  }
  if (click && e->button() == Qt::LeftButton) {
    const QPointF px = imagePointAt(e->position());
    if (!image_.isNull() && px.x() >= 0 && px.y() >= 0 && px.x() < image_.width() &&
        px.y() < image_.height()) {
      emit pixelClicked(px);
      emit pixelPicked(px.x(), px.y());
    }
  }
}

bool VideoPane::event(QEvent* e) {
  // Escape cancels a drag or the draw mode before it becomes a window shortcut.
  if (e->type() == QEvent::ShortcutOverride && (boxDrag_.active() || drawMode_) &&
      static_cast<QKeyEvent*>(e)->key() == Qt::Key_Escape) {
    e->accept();
    return true;
  }
  return QWidget::event(e);
}

void VideoPane::keyPressEvent(QKeyEvent* e) {
  if (e->key() == Qt::Key_Escape && (boxDrag_.active() || drawMode_)) {
    cancelBoxDrag();
    setDrawMode(false);
    e->accept();
    return;
  }
  QWidget::keyPressEvent(e);
}

void VideoPane::mouseDoubleClickEvent(QMouseEvent*) {
  fit();
}
void VideoPane::resizeEvent(QResizeEvent*) {
  update();
}

}  // namespace s4d::ui
