// Box editing geometry and the video pane's mouse handling: the image/widget mapping under
// fit, zoom and pan, which handle a position grabs (in widget pixels at any zoom), the box a
// drag makes (clamped to the image, never thinner than the minimum), and simulated drags on
// the pane: an edge drag emits one boxEdited with the expected image box, a press that does
// not move is still pixelPicked, Shift+drag draws, Escape cancels, editing off pans as before.
#include <QSignalSpy>
#include <QTest>
#include <QWheelEvent>

#include "widgets/video/box_drag.h"
#include "widgets/video/video_pane.h"

using namespace s4d;
using namespace s4d::ui;

Q_DECLARE_METATYPE(s4d::Box2d)

namespace {
void expectBox(const Box2d& b, double x1, double y1, double x2, double y2) {
  QCOMPARE(b.x1, x1);
  QCOMPARE(b.y1, y1);
  QCOMPARE(b.x2, x2);
  QCOMPARE(b.y2, y2);
}
bool near(QPointF a, QPointF b) {
  return std::abs(a.x() - b.x()) < 1e-9 && std::abs(a.y() - b.y()) < 1e-9;
}
}  // namespace

class BoxDragTest : public QObject {
  Q_OBJECT

  // A 400 x 200 image in an 800 x 400 pane: fitted at 2 widget pixels per image pixel.
  std::unique_ptr<VideoPane> makePane() {
    auto pane = std::make_unique<VideoPane>();
    pane->resize(800, 400);
    QImage image(400, 200, QImage::Format_RGB888);
    image.fill(QColor(40, 60, 80));
    pane->setFrame(3, image);
    pane->setBoxEditingEnabled(true);
    pane->setEditableTrack(5, false, {{3, Box2d{100, 50, 200, 150}}, {4, Box2d{0, 0, 10, 10}}});
    pane->show();
    return pane;
  }
  static QPoint at(const VideoPane& pane, double u, double v) {
    return pane.widgetPointAt({u, v}).toPoint();
  }
  static void drag(VideoPane& pane, QPoint from, QPoint to,
                   Qt::KeyboardModifiers mods = Qt::NoModifier) {
    QTest::mousePress(&pane, Qt::LeftButton, mods, from);
    const QPoint mid = (from + to) / 2;
    QTest::mouseMove(&pane, mid);
    QTest::mouseMove(&pane, to);
    QTest::mouseRelease(&pane, Qt::LeftButton, mods, to);
  }

 private slots:
  void initTestCase() { qRegisterMetaType<s4d::Box2d>(); }

  void imageViewMapsBothWaysUnderZoomAndPan() {
    const ImageView fit = ImageView::fitted({800, 400}, {400, 400}, 1.0, {});
    QCOMPARE(fit.scale(), 1.0);
    QCOMPARE(fit.rect, QRectF(200, 0, 400, 400));
    const ImageView z = ImageView::fitted({800, 400}, {400, 400}, 2.0, {10, -20});
    QCOMPARE(z.scale(), 2.0);
    QCOMPARE(z.rect, QRectF(10, -220, 800, 800));
    QVERIFY(near(z.toWidget({100, 50}), {210, -120}));
    QVERIFY(near(z.toImage({210, -120}), {100, 50}));
    for (const QPointF p : {QPointF(0, 0), QPointF(399.5, 12.25), QPointF(-3, 500)})
      QVERIFY(near(z.toImage(z.toWidget(p)), p));
    QVERIFY(z.containsImagePoint({0, 0}));
    QVERIFY(!z.containsImagePoint({400, 10}));
    QVERIFY(!ImageView::fitted({800, 400}, {}, 1.0, {}).valid());
  }

  void hitTestingGrabsCornersEdgesAndInsideInWidgetPixels() {
    // Image box (100,100)-(200,300) sits at widget (300,100)-(400,300).
    const ImageView view = ImageView::fitted({800, 400}, {400, 400}, 1.0, {});
    const Box2d box{100, 100, 200, 300};
    QCOMPARE(hitBox(box, view, {300, 100}), BoxHandle::kTopLeft);
    QCOMPARE(hitBox(box, view, {404, 296}), BoxHandle::kBottomRight);
    QCOMPARE(hitBox(box, view, {402, 200}), BoxHandle::kRight);
    QCOMPARE(hitBox(box, view, {350, 98}), BoxHandle::kTop);
    QCOMPARE(hitBox(box, view, {295, 200}), BoxHandle::kLeft);
    QCOMPARE(hitBox(box, view, {350, 200}), BoxHandle::kInside);
    QCOMPARE(hitBox(box, view, {350, 310}), BoxHandle::kNone);
    QCOMPARE(hitBox(box, view, {290, 200}), BoxHandle::kNone);
    // At 4x zoom the grab distance stays 6 widget pixels (1.5 image pixels).
    const ImageView z = ImageView::fitted({800, 400}, {400, 400}, 4.0, {});
    const QPointF left = z.toWidget({100, 200});
    QCOMPARE(hitBox(box, z, left + QPointF(-5, 0)), BoxHandle::kLeft);
    QCOMPARE(hitBox(box, z, left + QPointF(-8, 0)), BoxHandle::kNone);
    QCOMPARE(hitBox(box, z, left + QPointF(8, 0)), BoxHandle::kInside);
    // A box 4 widget pixels wide: the nearer edge wins.
    const Box2d thin{100, 100, 104, 300};
    QCOMPARE(hitBox(thin, view, {300.5, 200}), BoxHandle::kLeft);
    QCOMPARE(hitBox(thin, view, {303.5, 200}), BoxHandle::kRight);
  }

  void dragsResizeMoveAndStayInTheImage() {
    const QSizeF image(400, 400);
    const Box2d b{100, 100, 200, 300};
    expectBox(dragBox(b, BoxHandle::kRight, {30, 99}, image), 100, 100, 230, 300);
    expectBox(dragBox(b, BoxHandle::kTopLeft, {-10, -20}, image), 90, 80, 200, 300);
    // Past the opposite edge: stops at the minimum size.
    expectBox(dragBox(b, BoxHandle::kLeft, {150, 0}, image), 198, 100, 200, 300);
    expectBox(dragBox(b, BoxHandle::kTop, {0, 500}, image), 100, 298, 200, 300);
    // Edges stop at the image border; a move keeps the size and stays inside.
    expectBox(dragBox(b, BoxHandle::kBottom, {0, 250}, image), 100, 100, 200, 400);
    expectBox(dragBox(b, BoxHandle::kInside, {-150, 20}, image), 0, 120, 100, 320);
    expectBox(dragBox(b, BoxHandle::kInside, {0, 300}, image), 100, 200, 200, 400);
    // A box already partly outside is not clipped by grabbing it, nor pushed further out.
    const Box2d out{-20, 10, 50, 60};
    expectBox(dragBox(out, BoxHandle::kRight, {5, 0}, image), -20, 10, 55, 60);
    expectBox(dragBox(out, BoxHandle::kInside, {-10, 0}, image), -20, 10, 50, 60);
    expectBox(dragBox(out, BoxHandle::kInside, {10, 0}, image), -10, 10, 60, 60);
    // Drawing: any two corners, clipped.
    expectBox(spanBox({300, 50}, {120, 420}, image), 120, 50, 300, 400);
  }

  void aDragStartsOnlyPastTheStartDistance() {
    const ImageView z = ImageView::fitted({800, 400}, {400, 400}, 2.0, {});
    BoxDrag d;
    const Box2d box{100, 100, 200, 300};
    const QPointF press = z.toWidget({200, 200});
    d.beginAdjust(5, 7, box, BoxHandle::kRight, press, z);
    QVERIFY(d.active());
    QVERIFY(!d.moveTo(press + QPointF(1, 1), z));
    QVERIFY(!d.moved());
    QVERIFY(d.moveTo(press + QPointF(20, 0), z));  // 20 widget pixels = 10 image pixels
    QVERIFY(d.moved());
    expectBox(d.box(), 100, 100, 210, 300);
    QCOMPARE(d.trackId(), 5);
    QCOMPARE(d.frame(), 7);
    d.cancel();
    QVERIFY(!d.active());
  }

  void paneEdgeDragEmitsOneEditInImagePixels() {
    auto pane = makePane();
    QCOMPARE(pane->imageView().scale(), 2.0);
    QSignalSpy edited(pane.get(), &VideoPane::boxEdited);
    QSignalSpy picked(pane.get(), &VideoPane::pixelPicked);
    drag(*pane, at(*pane, 200, 100), at(*pane, 200, 100) + QPoint(40, 30));  // right edge
    QCOMPARE(edited.count(), 1);
    QCOMPARE(picked.count(), 0);
    QCOMPARE(edited[0][0].toInt(), 5);
    QCOMPARE(edited[0][1].toInt(), 3);
    expectBox(edited[0][2].value<Box2d>(), 100, 50, 220, 150);
    // Inside: moves; a corner: two edges.
    drag(*pane, at(*pane, 150, 100), at(*pane, 150, 100) + QPoint(-20, 10));
    QCOMPARE(edited.count(), 2);
    expectBox(edited[1][2].value<Box2d>(), 90, 55, 190, 155);
    drag(*pane, at(*pane, 100, 150), at(*pane, 100, 150) + QPoint(-10, 20));
    expectBox(edited[2][2].value<Box2d>(), 95, 50, 200, 160);
    QVERIFY(!pane->boxDrag().active());
  }

  void aPressThatDoesNotMoveIsStillAClick() {
    auto pane = makePane();
    QSignalSpy edited(pane.get(), &VideoPane::boxEdited);
    QSignalSpy picked(pane.get(), &VideoPane::pixelPicked);
    QTest::mouseClick(pane.get(), Qt::LeftButton, Qt::NoModifier, at(*pane, 150, 100));
    QTest::mouseClick(pane.get(), Qt::LeftButton, Qt::NoModifier, at(*pane, 200, 100));  // edge
    QTest::mouseClick(pane.get(), Qt::LeftButton, Qt::NoModifier, at(*pane, 300, 20));   // empty
    QCOMPARE(edited.count(), 0);
    QCOMPARE(picked.count(), 3);
    QCOMPARE(picked[0][0].toDouble(), 150.0);
    QCOMPARE(picked[0][1].toDouble(), 100.0);
    QCOMPARE(picked[2][0].toDouble(), 300.0);
  }

  void shiftDragDrawsAndDrawModeIsOneShot() {
    auto pane = makePane();
    QSignalSpy edited(pane.get(), &VideoPane::boxEdited);
    drag(*pane, at(*pane, 300, 150), at(*pane, 250, 20), Qt::ShiftModifier);
    QCOMPARE(edited.count(), 1);
    QCOMPARE(edited[0][0].toInt(), 5);
    expectBox(edited[0][2].value<Box2d>(), 250, 20, 300, 150);
    // Draw mode with no track selected: a box for a new track (-1), then the mode is off.
    pane->setEditableTrack(-1, false, {});
    QSignalSpy mode(pane.get(), &VideoPane::drawModeChanged);
    pane->setDrawMode(true);
    drag(*pane, at(*pane, 10, 10), at(*pane, 60, 110));
    QCOMPARE(edited.count(), 2);
    QCOMPARE(edited[1][0].toInt(), -1);
    expectBox(edited[1][2].value<Box2d>(), 10, 10, 60, 110);
    QVERIFY(!pane->drawMode());
    QCOMPARE(mode.count(), 2);
    // Another frame: the editable box of that frame is the one grabbed.
    pane->setEditableTrack(5, false, {{4, Box2d{0, 0, 10, 10}}});
    QImage image(400, 200, QImage::Format_RGB888);
    image.fill(Qt::black);
    pane->setFrame(4, image);
    drag(*pane, at(*pane, 10, 10), at(*pane, 10, 10) + QPoint(20, 20));
    QCOMPARE(edited.count(), 3);
    QCOMPARE(edited[2][1].toInt(), 4);
    expectBox(edited[2][2].value<Box2d>(), 0, 0, 20, 20);
  }

  void escapeCancelsTheDrag() {
    auto pane = makePane();
    QSignalSpy edited(pane.get(), &VideoPane::boxEdited);
    QSignalSpy picked(pane.get(), &VideoPane::pixelPicked);
    const QPoint from = at(*pane, 200, 100);
    QTest::mousePress(pane.get(), Qt::LeftButton, Qt::NoModifier, from);
    QTest::mouseMove(pane.get(), from + QPoint(30, 0));
    QVERIFY(pane->boxDrag().moved());
    expectBox(pane->boxDrag().box(), 100, 50, 215, 150);  // shown live
    QTest::keyClick(pane.get(), Qt::Key_Escape);
    QVERIFY(!pane->boxDrag().active());
    QTest::mouseMove(pane.get(), from + QPoint(60, 0));
    QTest::mouseRelease(pane.get(), Qt::LeftButton, Qt::NoModifier, from + QPoint(60, 0));
    QCOMPARE(edited.count(), 0);
    QCOMPARE(picked.count(), 0);
    pane->setDrawMode(true);
    QTest::keyClick(pane.get(), Qt::Key_Escape);
    QVERIFY(!pane->drawMode());
  }

  void zoomedAndPannedDragsMapToTheSameImagePixels() {
    auto pane = makePane();
    const QPointF centre(400, 200);
    QWheelEvent wheel(centre, pane->mapToGlobal(centre), QPoint(), QPoint(0, 240), Qt::NoButton,
                      Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(pane.get(), &wheel);
    QVERIFY(pane->zoom() > 1.4);
    // Pan by dragging empty image (not on the box).
    const QPoint empty = at(*pane, 300, 80);
    drag(*pane, empty, empty + QPoint(-50, 0));
    QSignalSpy edited(pane.get(), &VideoPane::boxEdited);
    const double s = pane->imageView().scale();
    QVERIFY(s > 2.9);
    drag(*pane, at(*pane, 100, 100), at(*pane, 100, 100) + QPoint(int(-10 * s), 0));
    QCOMPARE(edited.count(), 1);
    const Box2d b = edited[0][2].value<Box2d>();
    QVERIFY2(std::abs(b.x1 - 90) < 0.5, qPrintable(QString::number(b.x1)));
    QCOMPARE(b.x2, 200.0);
  }

  void withEditingOffDragsPanAndClicksPick() {
    auto pane = makePane();
    pane->setBoxEditingEnabled(false);
    QSignalSpy edited(pane.get(), &VideoPane::boxEdited);
    QSignalSpy picked(pane.get(), &VideoPane::pixelPicked);
    drag(*pane, at(*pane, 200, 100), at(*pane, 200, 100) + QPoint(40, 0));
    drag(*pane, at(*pane, 200, 100), at(*pane, 200, 100) + QPoint(40, 0), Qt::ShiftModifier);
    QTest::mouseClick(pane.get(), Qt::LeftButton, Qt::NoModifier, at(*pane, 150, 100));
    QCOMPARE(edited.count(), 0);
    QCOMPARE(picked.count(), 1);
  }
};

QTEST_MAIN(BoxDragTest)
#include "test_box_drag.moc"
