// The 3D viewport renders a known scene through the OpenGL backend (xcb, under xvfb-run):
// background and object pixels, after a resize and after a mouse drag, in VTK's image and on
// the screen. Runs at device pixel ratio 1 and, as a second ctest entry, with
// QT_SCALE_FACTOR=2.
#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCubeSource.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <QApplication>
#include <QMouseEvent>
#include <QScreen>
#include <QTest>

#include "core/model/point_cloud.h"
#include "vtk_error_guard.h"
#include "widgets/layers/point_cloud_layer.h"
#include "widgets/viewport/viewport_widget.h"
#include "widgets/viewport/vtk_gl_widget.h"

using s4d::ui::ViewportWidget;

namespace {

bool isRed(QColor c) {
  return c.red() > 150 && c.green() < 90 && c.blue() < 90;
}
bool isBackground(QColor c) {
  return c.red() < 30 && c.green() < 30 && c.blue() > 150;
}

vtkSmartPointer<vtkActor> addSphere(vtkRenderer* r, double x, double y, double z, double radius,
                                    double red, double green, double blue) {
  auto src = vtkSmartPointer<vtkSphereSource>::New();
  src->SetCenter(x, y, z);
  src->SetRadius(radius);
  src->SetThetaResolution(32);
  src->SetPhiResolution(32);
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputConnection(src->GetOutputPort());
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(red, green, blue);
  actor->GetProperty()->SetAmbient(1.0);
  actor->GetProperty()->SetDiffuse(0.0);
  r->AddActor(actor);
  return actor;
}

int differingPixels(const QImage& a, const QImage& b) {
  if (a.size() != b.size()) return a.width() * a.height();
  int n = 0;
  for (int y = 0; y < a.height(); y += 2)
    for (int x = 0; x < a.width(); x += 2)
      if (a.pixel(x, y) != b.pixel(x, y)) ++n;
  return n;
}

}  // namespace

class ViewportGlTest : public QObject {
  Q_OBJECT
 private:
  CountingOutputWindow* vtkErrors_ = nullptr;

 private slots:
  void initTestCase() {
    vtkErrors_ = installVtkErrorGuard();
    QCOMPARE(QGuiApplication::platformName(), QString("xcb"));
  }

  void rendersKnownSceneResizesAndRotates() {
    QWidget window;
    window.resize(400, 300);
    auto* vp = new ViewportWidget(&window);
    vp->setGeometry(0, 0, 400, 300);
    QCOMPARE(vp->backend(), ViewportWidget::Backend::OpenGL);
    vtkRenderer* r = vp->renderer();
    r->GradientBackgroundOff();
    r->SetBackground(0.0, 0.0, 1.0);
    addSphere(r, 0, 0, 0, 1.0, 1.0, 0.0, 0.0);
    addSphere(r, 2.2, 0, 0, 0.5, 0.0, 1.0, 0.0);  // off-centre, so rotation changes the image
    r->ResetCamera();
    r->GetActiveCamera()->Zoom(1.3);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    vp->requestRender();
    QTest::qWait(100);

    const double dpr = vp->devicePixelRatioF();
    QImage img = vp->grabImage();
    QCOMPARE(img.width(), static_cast<int>(400 * dpr + 0.5));
    QCOMPARE(img.height(), static_cast<int>(300 * dpr + 0.5));
    const QColor centre = img.pixelColor(img.width() * 0.4, img.height() / 2);
    QVERIFY2(isRed(centre), qPrintable(centre.name()));
    const QColor corner = img.pixelColor(3, 3);
    QVERIFY2(isBackground(corner), qPrintable(corner.name()));
    // What the X server shows in the view's place is that image too (not only VTK's buffer).
    const QImage onScreen = QGuiApplication::primaryScreen()
                                ->grabWindow(window.winId(), vp->x(), vp->y(), 400, 300)
                                .toImage();
    QVERIFY(!onScreen.isNull());
    const QColor shownCentre = onScreen.pixelColor(onScreen.width() * 0.4, onScreen.height() / 2);
    QVERIFY2(isRed(shownCentre), qPrintable(shownCentre.name()));
    QVERIFY2(isBackground(onScreen.pixelColor(3, 3)), qPrintable(onScreen.pixelColor(3, 3).name()));

    // Resize: the image follows the new size, the scene stays drawn.
    vp->setGeometry(0, 0, 300, 200);
    window.resize(300, 200);
    QTest::qWait(100);
    vp->resetCamera();
    img = vp->grabImage();
    QCOMPARE(img.width(), static_cast<int>(300 * dpr + 0.5));
    QCOMPARE(img.height(), static_cast<int>(200 * dpr + 0.5));
    bool anyRed = false;
    for (int x = 0; x < img.width(); x += 3)
      anyRed = anyRed || isRed(img.pixelColor(x, img.height() / 2));
    QVERIFY(anyRed);
    QVERIFY(isBackground(img.pixelColor(2, 2)));

    // Drag with the left button: the trackball rotates the camera and the image changes.
    double before[3];
    r->GetActiveCamera()->GetPosition(before);
    const QImage beforeImg = vp->grabImage();
    QWidget* surface = vp->surfaceWidget();
    const QPointF start(100, 100);
    auto send = [&](QEvent::Type type, QPointF pos, Qt::MouseButton button,
                    Qt::MouseButtons buttons) {
      QMouseEvent e(type, pos, surface->mapToGlobal(pos), button, buttons, Qt::NoModifier);
      QApplication::sendEvent(surface, &e);
    };
    send(QEvent::MouseButtonPress, start, Qt::LeftButton, Qt::LeftButton);
    for (int i = 1; i <= 10; ++i)
      send(QEvent::MouseMove, start + QPointF(8.0 * i, 2.0 * i), Qt::NoButton, Qt::LeftButton);
    send(QEvent::MouseButtonRelease, start + QPointF(80, 20), Qt::LeftButton, Qt::NoButton);
    QTest::qWait(50);
    double after[3];
    r->GetActiveCamera()->GetPosition(after);
    const double moved =
        std::hypot(after[0] - before[0], after[1] - before[1], after[2] - before[2]);
    QVERIFY2(moved > 0.1, qPrintable(QString::number(moved)));
    const QImage afterImg = vp->grabImage();
    QVERIFY(differingPixels(beforeImg, afterImg) > 50);

    // Wheel forward zooms in: the camera gets closer to the focal point.
    const double distBefore = r->GetActiveCamera()->GetDistance();
    QWheelEvent wheel(QPointF(150, 100), surface->mapToGlobal(QPointF(150, 100)), QPoint(),
                      QPoint(0, 120), Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(surface, &wheel);
    QVERIFY(r->GetActiveCamera()->GetDistance() < distBefore);
    QCOMPARE(vtkErrors_->errors, 0);
  }

  void drawsAgainAfterMovingToAnotherWindow() {
    // The view's X window is made anew in its new top-level: VTK must draw into the new one.
    QWidget first, second;
    first.resize(240, 180);
    second.resize(240, 180);
    auto* vp = new ViewportWidget(&first);
    vp->setGeometry(0, 0, 240, 180);
    vtkRenderer* r = vp->renderer();
    r->GradientBackgroundOff();
    r->SetBackground(0.0, 0.0, 1.0);
    addSphere(r, 0, 0, 0, 1.0, 1.0, 0.0, 0.0);
    r->ResetCamera();
    first.show();
    QVERIFY(QTest::qWaitForWindowExposed(&first));
    QImage img = vp->grabImage();
    QVERIFY(isRed(img.pixelColor(img.width() / 2, img.height() / 2)));
    vp->setParent(&second);
    vp->setGeometry(0, 0, 240, 180);
    vp->show();
    second.show();
    QVERIFY(QTest::qWaitForWindowExposed(&second));
    vp->requestRender();
    QTest::qWait(50);
    img = vp->grabImage();
    QVERIFY(!img.isNull());
    QVERIFY2(isRed(img.pixelColor(img.width() / 2, img.height() / 2)),
             qPrintable(img.pixelColor(img.width() / 2, img.height() / 2).name()));
    const QImage onScreen =
        QGuiApplication::primaryScreen()->grabWindow(second.winId(), 0, 0, 240, 180).toImage();
    const QColor shown = onScreen.pixelColor(onScreen.width() / 2, onScreen.height() / 2);
    QVERIFY2(isRed(shown), qPrintable(shown.name()));
    QCOMPARE(vtkErrors_->errors, 0);
  }

  void pointLayerTogglesVisibly() {
    QWidget window;
    window.resize(320, 240);
    auto* vp = new ViewportWidget(&window);
    vp->setGeometry(0, 0, 320, 240);
    vtkRenderer* r = vp->renderer();
    r->GradientBackgroundOff();
    r->SetBackground(0.0, 0.0, 1.0);
    s4d::PointCloud cloud;
    for (int i = -40; i <= 40; ++i)
      for (int j = -40; j <= 40; ++j) cloud.xyz.emplace_back(i * 0.025f, j * 0.025f, 0.0f);
    s4d::ui::PointCloudLayer layer(r, "test");
    layer.setColourBy(s4d::ui::PointCloudLayer::ColourBy::Solid);
    layer.setSolidColour(QColor(255, 0, 0));
    layer.setPointSize(4);
    layer.setCloud(cloud, 7);
    QCOMPARE(layer.tag(), 7);
    QCOMPARE(layer.pointCount(), cloud.size());
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    vp->resetCamera();
    QImage img = vp->grabImage();
    QVERIFY(isRed(img.pixelColor(img.width() / 2, img.height() / 2)));
    layer.setVisible(false);
    vp->requestRender();
    img = vp->grabImage();
    QVERIFY(isBackground(img.pixelColor(img.width() / 2, img.height() / 2)));
    QCOMPARE(vtkErrors_->errors, 0);
  }
};

int main(int argc, char** argv) {
  s4d::ui::VtkGlWidget::prepareApplication();
  QApplication app(argc, argv);
  ViewportGlTest test;
  return QTest::qExec(&test, argc, argv);
}
#include "test_viewport_gl.moc"
