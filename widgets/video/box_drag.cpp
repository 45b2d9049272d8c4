#include "widgets/video/box_drag.h"

#include <algorithm>
#include <cmath>

namespace s4d::ui {
namespace {

double clampTo(double v, double lo, double hi) {
  return std::min(std::max(v, lo), std::max(lo, hi));
}

}  // namespace

ImageView ImageView::fitted(QSizeF widget, QSizeF image, double zoom, QPointF pan) {
  ImageView view;
  view.imageSize = image;
  if (image.isEmpty() || widget.isEmpty()) return view;
  const double s =
      std::min(widget.width() / image.width(), widget.height() / image.height()) * zoom;
  const QSizeF size(image.width() * s, image.height() * s);
  view.rect = QRectF(QPointF((widget.width() - size.width()) / 2 + pan.x(),
                             (widget.height() - size.height()) / 2 + pan.y()),
                     size);
  return view;
}

double ImageView::scale() const {
  return valid() ? rect.width() / imageSize.width() : 1.0;
}

QPointF ImageView::toImage(QPointF p) const {
  if (!valid()) return {-1, -1};
  return {(p.x() - rect.left()) / rect.width() * imageSize.width(),
          (p.y() - rect.top()) / rect.height() * imageSize.height()};
}

QPointF ImageView::toWidget(QPointF p) const {
  if (!valid()) return {};
  return {rect.left() + p.x() / imageSize.width() * rect.width(),
          rect.top() + p.y() / imageSize.height() * rect.height()};
}

bool ImageView::containsImagePoint(QPointF p) const {
  return valid() && p.x() >= 0 && p.y() >= 0 && p.x() < imageSize.width() &&
         p.y() < imageSize.height();
}

BoxHandle hitBox(const Box2d& box, const ImageView& view, QPointF pos,
                 const BoxDragOptions& options) {
  if (!view.valid()) return BoxHandle::kNone;
  const QPointF a = view.toWidget({box.x1, box.y1});
  const QPointF b = view.toWidget({box.x2, box.y2});
  const double g = options.grabDistance;
  const double dl = std::abs(pos.x() - a.x()), dr = std::abs(pos.x() - b.x());
  const double dt = std::abs(pos.y() - a.y()), db = std::abs(pos.y() - b.y());
  const bool inX = pos.x() >= a.x() - g && pos.x() <= b.x() + g;
  const bool inY = pos.y() >= a.y() - g && pos.y() <= b.y() + g;
  if (!inX || !inY) return BoxHandle::kNone;
  // On a box narrower than two grab distances the nearer edge wins.
  const bool left = dl <= g && dl <= dr, right = dr <= g && dr < dl;
  const bool top = dt <= g && dt <= db, bottom = db <= g && db < dt;
  if (top && left) return BoxHandle::kTopLeft;
  if (top && right) return BoxHandle::kTopRight;
  if (bottom && left) return BoxHandle::kBottomLeft;
  if (bottom && right) return BoxHandle::kBottomRight;
  if (left) return BoxHandle::kLeft;
  if (right) return BoxHandle::kRight;
  if (top) return BoxHandle::kTop;
  if (bottom) return BoxHandle::kBottom;
  if (pos.x() > a.x() && pos.x() < b.x() && pos.y() > a.y() && pos.y() < b.y())
    return BoxHandle::kInside;
  return BoxHandle::kNone;
}

Box2d dragBox(const Box2d& s, BoxHandle handle, QPointF delta, QSizeF image,
              const BoxDragOptions& options) {
  const double w = image.width(), h = image.height(), m = options.minSize;
  Box2d out = s;
  if (handle == BoxHandle::kInside) {
    // Never further out of the image than the box already was.
    const double dx = clampTo(delta.x(), std::min(0.0, -s.x1), std::max(0.0, w - s.x2));
    const double dy = clampTo(delta.y(), std::min(0.0, -s.y1), std::max(0.0, h - s.y2));
    return {s.x1 + dx, s.y1 + dy, s.x2 + dx, s.y2 + dy};
  }
  const bool left = handle == BoxHandle::kLeft || handle == BoxHandle::kTopLeft ||
                    handle == BoxHandle::kBottomLeft;
  const bool right = handle == BoxHandle::kRight || handle == BoxHandle::kTopRight ||
                     handle == BoxHandle::kBottomRight;
  const bool top =
      handle == BoxHandle::kTop || handle == BoxHandle::kTopLeft || handle == BoxHandle::kTopRight;
  const bool bottom = handle == BoxHandle::kBottom || handle == BoxHandle::kBottomLeft ||
                      handle == BoxHandle::kBottomRight;
  if (left) out.x1 = clampTo(s.x1 + delta.x(), std::min(0.0, s.x1), s.x2 - m);
  if (right) out.x2 = std::max(std::min(s.x2 + delta.x(), std::max(w, s.x2)), s.x1 + m);
  if (top) out.y1 = clampTo(s.y1 + delta.y(), std::min(0.0, s.y1), s.y2 - m);
  if (bottom) out.y2 = std::max(std::min(s.y2 + delta.y(), std::max(h, s.y2)), s.y1 + m);
  return out;
}

Box2d spanBox(QPointF a, QPointF b, QSizeF image) {
  const double ax = std::clamp(a.x(), 0.0, image.width()),
               bx = std::clamp(b.x(), 0.0, image.width());
  const double ay = std::clamp(a.y(), 0.0, image.height()),
               by = std::clamp(b.y(), 0.0, image.height());
  return {std::min(ax, bx), std::min(ay, by), std::max(ax, bx), std::max(ay, by)};
}

Qt::CursorShape cursorForHandle(BoxHandle handle) {
  switch (handle) {
    case BoxHandle::kInside:
      return Qt::SizeAllCursor;
    case BoxHandle::kLeft:
    case BoxHandle::kRight:
      return Qt::SizeHorCursor;
    case BoxHandle::kTop:
    case BoxHandle::kBottom:
      return Qt::SizeVerCursor;
    case BoxHandle::kTopLeft:
    case BoxHandle::kBottomRight:
      return Qt::SizeFDiagCursor;
    case BoxHandle::kTopRight:
    case BoxHandle::kBottomLeft:
      return Qt::SizeBDiagCursor;
    case BoxHandle::kNone:
      break;
  }
  return Qt::ArrowCursor;
}

void BoxDrag::beginAdjust(int trackId, int frame, const Box2d& box, BoxHandle handle,
                          QPointF widgetPos, const ImageView& view) {
  kind_ = Kind::kAdjust;
  handle_ = handle;
  trackId_ = trackId;
  frame_ = frame;
  start_ = box_ = box;
  pressWidget_ = widgetPos;
  pressImage_ = view.toImage(widgetPos);
  moved_ = false;
}

void BoxDrag::beginDraw(int trackId, int frame, QPointF widgetPos, const ImageView& view) {
  kind_ = Kind::kDraw;
  handle_ = BoxHandle::kBottomRight;
  trackId_ = trackId;
  frame_ = frame;
  pressWidget_ = widgetPos;
  pressImage_ = view.toImage(widgetPos);
  start_ = box_ = spanBox(pressImage_, pressImage_, view.imageSize);
  moved_ = false;
}

bool BoxDrag::moveTo(QPointF widgetPos, const ImageView& view, const BoxDragOptions& options) {
  if (!active()) return false;
  if (!moved_ && (widgetPos - pressWidget_).manhattanLength() < options.startDistance) return false;
  moved_ = true;
  const QPointF image = view.toImage(widgetPos);
  box_ = kind_ == Kind::kDraw
             ? spanBox(pressImage_, image, view.imageSize)
             : dragBox(start_, handle_, image - pressImage_, view.imageSize, options);
  return true;
}

}  // namespace s4d::ui
