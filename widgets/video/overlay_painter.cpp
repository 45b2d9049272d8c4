#include "widgets/video/overlay_painter.h"

#include <QPainterPath>
#include <QPolygonF>
#include <QVector>
#include <algorithm>

namespace s4d::ui {
namespace {

QColor toQColor(const overlay::Rgb& c, int alpha = 255) {
  return QColor(c.r, c.g, c.b, alpha);
}
QPointF toPoint(const Eigen::Vector2f& p) {
  return {p.x(), p.y()};
}

void paintPoints(QPainter& p, const std::vector<overlay::ColouredPoint>& points, double size) {
  // Squares, not ellipses: tens of thousands of them per frame must stay cheap.
  const double half = size / 2;
  for (const auto& pt : points)
    p.fillRect(QRectF(pt.pixel.x() - half, pt.pixel.y() - half, size, size), toQColor(pt.colour));
}

void paintSegments(QPainter& p, const std::vector<overlay::Segment2d>& segments, double width) {
  // One drawLines call per run of equal colours (a wireframe is 20k edges of one colour).
  QPen pen;
  pen.setWidthF(width);
  pen.setCapStyle(Qt::RoundCap);
  QVector<QLineF> batch;
  for (std::size_t i = 0; i < segments.size();) {
    const overlay::Rgb colour = segments[i].colour;
    batch.clear();
    for (; i < segments.size() && segments[i].colour == colour; ++i)
      batch.push_back(QLineF(toPoint(segments[i].a), toPoint(segments[i].b)));
    pen.setColor(toQColor(colour));
    p.setPen(pen);
    p.drawLines(batch);
  }
}

}  // namespace

void paintOverlay(QPainter& p, const overlay::FrameOverlay& o, const OverlayPaintOptions& opt) {
  const double k = 1.0 / std::max(1e-6, opt.pixelScale);  // widget pixels -> image pixels
  p.save();
  p.setRenderHint(QPainter::Antialiasing, false);
  paintPoints(p, o.lidarPoints, opt.pointSize * k);
  paintPoints(p, o.performerPoints, opt.pointSize * k);
  if (!o.meshTriangles.empty()) {
    p.setPen(Qt::NoPen);
    for (const auto& t : o.meshTriangles) {
      p.setBrush(toQColor(t.colour, opt.meshAlpha));
      const QPointF tri[3] = {toPoint(t.p[0]), toPoint(t.p[1]), toPoint(t.p[2])};
      p.drawPolygon(tri, 3);
    }
  }
  paintSegments(p, o.meshEdges, opt.meshWidth * k);
  p.setRenderHint(QPainter::Antialiasing, true);
  paintSegments(p, o.skeletonBones, opt.boneWidth * k);
  paintPoints(p, o.keypoints, opt.keypointSize * k);
  QFont font = p.font();
  font.setPointSizeF(std::max(4.0, 9.0 * k));
  p.setFont(font);
  for (const auto& b : o.boxes) {
    if (b.trackId >= 0 && b.trackId == opt.hiddenTrack) continue;
    const bool white =
        b.trackId >= 0 && std::find(opt.highlightedTracks.begin(), opt.highlightedTracks.end(),
                                    b.trackId) != opt.highlightedTracks.end();
    QPen pen(white ? QColor(255, 255, 255) : toQColor(b.colour));
    pen.setWidthF((b.performer ? 2 * opt.boxWidth : opt.boxWidth) * k);
    p.setPen(pen);
    p.setBrush(Qt::NoBrush);
    const QRectF r(b.box.x1, b.box.y1, b.box.width(), b.box.height());
    p.drawRect(r);
    const QString label = (b.trackId >= 0 ? QString("#%1").arg(b.trackId) : QString("det")) +
                          (b.performer ? QStringLiteral(" performer") : QString());
    const QRectF text(r.left(), r.top() - 14 * k, std::max(r.width(), 90 * k), 14 * k);
    p.fillRect(text, QColor(0, 0, 0, 140));
    p.drawText(text, Qt::AlignLeft | Qt::AlignVCenter, label);
  }
  p.restore();
}

}  // namespace s4d::ui
