#pragma once
// Shows the video frame for the playhead, fitted to the pane; wheel zooms around the
// cursor, drag pans, double-click fits again. Hovering reports the pixel under the cursor;
// clicking selects it (used for PnP correspondences and picking tracks).
//
// Box editing (the track editor, when enabled): the selected track's box on the shown frame
// is drawn with handles; dragging an edge or corner resizes it, dragging inside moves it,
// and Shift+drag (or a drag in draw mode) on the image draws a new box for the selected
// track (no track selected: for a new one). The box follows the cursor; Escape cancels; the
// release emits boxEdited once. A press that does not move is still a click.

#include <QImage>
#include <QWidget>
#include <map>
#include <memory>
#include <vector>

#include "core/model/detection.h"
#include "core/overlay/overlay_primitives.h"
#include "widgets/video/box_drag.h"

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
  // Overlay boxes of these tracks are drawn white (the picked tracks).
  void setHighlightedTracks(std::vector<int> trackIds);

  // Box editing. The editable track's boxes (by video frame) are drawn by the pane in place
  // of the overlay's box of that track, so an edit shows at once.
  void setBoxEditingEnabled(bool on);
  bool boxEditingEnabled() const { return editing_; }
  void setEditableTrack(int trackId, bool performer, std::map<int, Box2d> boxesByFrame);
  int editableTrack() const { return editTrack_; }
  void setDrawMode(bool on);  // for one box: off again once drawn or cancelled
  bool drawMode() const { return drawMode_; }
  const BoxDrag& boxDrag() const { return boxDrag_; }
  void cancelBoxDrag();

  void fit();
  double zoom() const { return zoom_; }
  ImageView imageView() const;
  // Image pixel under a widget position (may be outside the image), and back.
  QPointF imagePointAt(QPointF widgetPos) const;
  QPointF widgetPointAt(QPointF imagePixel) const;

  QSize sizeHint() const override { return {480, 270}; }

 signals:
  void pixelHovered(QPointF pixel, QColor colour);
  void pixelClicked(QPointF pixel);
  void pixelPicked(double u, double v);  // the same click, image coordinates
  // A finished box drag on `videoFrame` (trackId -1: drawn with no track selected).
  void boxEdited(int trackId, int videoFrame, s4d::Box2d box);
  void drawModeChanged(bool on);

 protected:
  bool event(QEvent*) override;
  void paintEvent(QPaintEvent*) override;
  void wheelEvent(QWheelEvent*) override;
  void mousePressEvent(QMouseEvent*) override;
  void mouseMoveEvent(QMouseEvent*) override;
  void mouseReleaseEvent(QMouseEvent*) override;
  void mouseDoubleClickEvent(QMouseEvent*) override;
  void keyPressEvent(QKeyEvent*) override;
  void resizeEvent(QResizeEvent*) override;

 private:
  const Box2d* editableBoxShown() const;
  void paintEditableBox(QPainter& p, const ImageView& view) const;
  void updateHoverCursor(QPointF pos);

  QImage image_;
  std::shared_ptr<const overlay::FrameOverlay> overlay_;
  std::vector<int> highlighted_;
  QPointF hoverPixel_{-1, -1};
  QColor hoverColour_;
  QString message_;
  int index_ = -1;
  double zoom_ = 1.0;  // relative to fit
  QPointF offset_;     // pan, widget pixels
  bool dragging_ = false;
  QPointF pressPos_, lastPos_;

  bool editing_ = false, drawMode_ = false;
  int editTrack_ = -1;
  bool editPerformer_ = false;
  std::map<int, Box2d> editBoxes_;  // video frame -> box of the editable track
  BoxDrag boxDrag_;
  BoxDragOptions dragOptions_;
};

}  // namespace s4d::ui
