#pragma once
// Small markers over the video pane for the calibration pairs: a cross at each picked pixel
// of the shown video frame (hollow for pairs of other frames), a line to where the last solve
// projects its 3D point (the residual), red for outliers, and the pending pixel of a pair
// being picked. A transparent child of the pane: it leaves every mouse event to the pane
// and maps image pixels to the widget by the pane's own imagePointAt().

#include <QColor>
#include <QPointF>
#include <QPointer>
#include <QWidget>
#include <optional>
#include <vector>

namespace s4d::ui {

class VideoPane;

struct PairMarker {
  QPointF pixel;                     // picked, image pixels
  std::optional<QPointF> projected;  // after a solve
  int videoFrame = -1;
  bool outlier = false;
  bool selected = false;
  QString label;
};

class PairMarkerOverlay : public QWidget {
  Q_OBJECT
 public:
  explicit PairMarkerOverlay(VideoPane* pane);

  void setMarkers(std::vector<PairMarker> markers);
  void setPending(std::optional<QPointF> pixel, int videoFrame);
  const std::vector<PairMarker>& markers() const { return markers_; }
  // Where an image pixel is drawn in the pane (widget coordinates).
  QPointF toWidget(QPointF imagePixel) const;

 protected:
  void paintEvent(QPaintEvent*) override;
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  QPointer<VideoPane> pane_;
  std::vector<PairMarker> markers_;
  std::optional<QPointF> pending_;
  int pendingFrame_ = -1;
};

}  // namespace s4d::ui
