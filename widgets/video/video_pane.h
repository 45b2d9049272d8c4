#pragma once
// Shows the video frame for the playhead, fitted to the pane; wheel zooms around the
// cursor, drag pans, double-click fits again. Hovering reports the pixel under the cursor;
// clicking selects it (used for PnP correspondences).

#include <QImage>
#include <QWidget>
#include <memory>

#include "core/overlay/overlay_primitives.h"

namespace s4d::ui {

class VideoPane : public QWidget {
  Q_OBJECT
 public:
  explicit VideoPane(QWidget* parent = nullptr);

  void setFrame(int index, QImage image);
  void setMessage(const QString& message);  // shown instead of a frame (no video, error)
  void clear();
  int frameIndex() const { return index_; }
  const QImage& image() const { return image_; }
  const QString& message() const { return message_; }

  // Drawn over the frame whose index it names (a stale overlay is not drawn).
  void setOverlay(std::shared_ptr<const overlay::FrameOverlay> overlay);
  const overlay::FrameOverlay* overlay() const { return overlay_.get(); }
  bool overlayShown() const { return overlay_ && overlay_->videoFrame == index_; }

  void fit();
  double zoom() const { return zoom_; }
  // Image pixel under a widget position (may be outside the image).
  QPointF imagePointAt(QPointF widgetPos) const;

  QSize sizeHint() const override { return {480, 270}; }

 signals:
  void pixelHovered(QPointF pixel, QColor colour);
  void pixelClicked(QPointF pixel);
  void pixelPicked(double u, double v);  // the same click, image coordinates

 protected:
  void paintEvent(QPaintEvent*) override;
  void wheelEvent(QWheelEvent*) override;
  void mousePressEvent(QMouseEvent*) override;
  void mouseMoveEvent(QMouseEvent*) override;
  void mouseReleaseEvent(QMouseEvent*) override;
  void mouseDoubleClickEvent(QMouseEvent*) override;
  void resizeEvent(QResizeEvent*) override;

 private:
  QRectF imageRect() const;

  QImage image_;
  std::shared_ptr<const overlay::FrameOverlay> overlay_;
  QPointF hoverPixel_{-1, -1};
  QColor hoverColour_;
  QString message_;
  int index_ = -1;
  double zoom_ = 1.0;  // relative to fit
  QPointF offset_;     // pan, widget pixels
  bool dragging_ = false;
  QPointF pressPos_, lastPos_;
};

}  // namespace s4d::ui
