#pragma once
// The geometry of editing a 2D box with the mouse in the video pane: where the fitted, zoomed
// and panned image sits in the widget (both mappings), which handle of a box a widget
// position grabs, and the box a drag produces. Boxes are in image pixels; grab distances are
// in widget pixels so handles stay the same size at any zoom.

#include <QPointF>
#include <QRectF>
#include <QSizeF>
#include <Qt>

#include "core/model/detection.h"

namespace s4d::ui {

// The image's rectangle in the widget and the mapping between widget and image pixels.
struct ImageView {
  QRectF rect;       // where the image is drawn, widget pixels
  QSizeF imageSize;  // image pixels

  // The image fitted (aspect kept, centred) into `widget`, times `zoom`, moved by `pan`.
  static ImageView fitted(QSizeF widget, QSizeF image, double zoom, QPointF pan);
  bool valid() const { return !rect.isEmpty() && !imageSize.isEmpty(); }
  double scale() const;  // widget pixels per image pixel
  QPointF toImage(QPointF widgetPos) const;
  QPointF toWidget(QPointF imagePos) const;
  bool containsImagePoint(QPointF imagePos) const;
};

enum class BoxHandle {
  kNone,
  kInside,  // moves the box
  kLeft,
  kRight,
  kTop,
  kBottom,
  kTopLeft,
  kTopRight,
  kBottomLeft,
  kBottomRight,
};

struct BoxDragOptions {
  double grabDistance = 6.0;   // widget pixels either side of an edge that grab it
  double startDistance = 3.0;  // widget pixels a press must move to drag (less: a click)
  double minSize = 2.0;        // image pixels: a box never gets thinner than this
};

// The handle of `box` under widget position `pos`: corners before edges before the inside
// (a small box is still resizable). kNone outside the grab distance.
BoxHandle hitBox(const Box2d& box, const ImageView& view, QPointF pos,
                 const BoxDragOptions& options = {});

// `start` with `handle` dragged by `delta` image pixels. Edges stay inside the image and at
// least minSize from the opposite edge; a move keeps the size and does not push the box
// further out of the image than it was.
Box2d dragBox(const Box2d& start, BoxHandle handle, QPointF delta, QSizeF imageSize,
              const BoxDragOptions& options = {});

// The box spanned by two image points (drawing a new one), clipped to the image.
Box2d spanBox(QPointF a, QPointF b, QSizeF imageSize);

Qt::CursorShape cursorForHandle(BoxHandle handle);

// One drag from press to release: adjusting a box by a handle, or drawing a new one.
class BoxDrag {
 public:
  enum class Kind { kNone, kAdjust, kDraw };

  void beginAdjust(int trackId, int frame, const Box2d& box, BoxHandle handle, QPointF widgetPos,
                   const ImageView& view);
  void beginDraw(int trackId, int frame, QPointF widgetPos, const ImageView& view);
  // Follows the cursor; returns whether the box changed (repaint).
  bool moveTo(QPointF widgetPos, const ImageView& view, const BoxDragOptions& options = {});
  void cancel() { kind_ = Kind::kNone; }

  bool active() const { return kind_ != Kind::kNone; }
  Kind kind() const { return kind_; }
  // Moved past the start distance: the release is an edit, not a click.
  bool moved() const { return moved_; }
  int trackId() const { return trackId_; }
  int frame() const { return frame_; }
  const Box2d& box() const { return box_; }
  BoxHandle handle() const { return handle_; }

 private:
  Kind kind_ = Kind::kNone;
  BoxHandle handle_ = BoxHandle::kNone;
  int trackId_ = -1, frame_ = -1;
  Box2d start_, box_;
  QPointF pressWidget_, pressImage_;
  bool moved_ = false;
};

}  // namespace s4d::ui
