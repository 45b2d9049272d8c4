// The offscreen backend: under QT_QPA_PLATFORM=offscreen with an X display reachable (run by
// ctest under xvfb-run), the 3D view renders through VTK offscreen into an image; input still
// drives the camera.
#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <QApplication>
#include <QMouseEvent>
#include <QProcess>
#include <QTest>

#include "tests/support/test_support.h"
#include "vtk_error_guard.h"
#include "widgets/viewport/viewport_widget.h"

using s4d::ui::ViewportWidget;

class ViewportOffscreenTest : public QObject {
  Q_OBJECT
 private slots:
  // The GUI tests' leak check can fail: this test binary, run again with the preload and told
  // to leak one vtkPolyData, must exit with LeakSanitizer's code naming the allocation.
  void aLeakedVtkObjectFailsTheTest() {
    if (qEnvironmentVariableIsSet("S4D_LEAK_CANARY")) {
      vtkPolyData::New();  // leaked on purpose: the parent checks it is reported
      return;
    }
    const std::string preload = s4d::test::leakCheckPreload();
    if (preload.empty()) QSKIP("GUI tests run without the LeakSanitizer preload here");
    QProcess child;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert("LD_PRELOAD", QString::fromStdString(preload));
    env.insert("LSAN_OPTIONS", "exitcode=23:fast_unwind_on_malloc=0");
    env.insert("S4D_LEAK_CANARY", "1");
    child.setProcessEnvironment(env);
    child.start(QCoreApplication::applicationFilePath(), {"aLeakedVtkObjectFailsTheTest"});
    QVERIFY(child.waitForFinished(60000));
    const QString report = QString::fromLocal8Bit(child.readAllStandardError());
    QCOMPARE(child.exitCode(), 23);
    QVERIFY2(report.contains("LeakSanitizer: detected memory leaks"), qPrintable(report));
    QVERIFY2(report.contains("vtkPolyData"), qPrintable(report.left(2000)));
  }
  void rendersIntoAnImageAndFollowsTheMouse() {
    CountingOutputWindow* errors = installVtkErrorGuard();
    QCOMPARE(QGuiApplication::platformName(), QString("offscreen"));
    QWidget window;
    window.resize(320, 240);
    auto* vp = new ViewportWidget(&window);
    vp->setGeometry(0, 0, 320, 240);
    QCOMPARE(vp->backend(), ViewportWidget::Backend::Offscreen);
    vtkRenderer* r = vp->renderer();
    r->GradientBackgroundOff();
    r->SetBackground(0, 0, 1);
    auto src = vtkSmartPointer<vtkSphereSource>::New();
    src->SetRadius(1.0);
    src->SetCenter(0.8, 0, 0);
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputConnection(src->GetOutputPort());
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->GetProperty()->SetColor(1, 0, 0);
    actor->GetProperty()->SetAmbient(1);
    actor->GetProperty()->SetDiffuse(0);
    r->AddActor(actor);
    window.show();
    vp->resetCamera();
    QTRY_VERIFY_WITH_TIMEOUT(!vp->grabImage().isNull(), 5000);
    QTest::qWait(50);
    QImage img = vp->grabImage();
    QCOMPARE(img.width(), 320);
    QCOMPARE(img.height(), 240);
    const QColor centre = img.pixelColor(160, 120);
    QVERIFY2(centre.red() > 150 && centre.blue() < 90, qPrintable(centre.name()));
    const QColor corner = img.pixelColor(2, 2);
    QVERIFY2(corner.blue() > 150 && corner.red() < 30, qPrintable(corner.name()));

    double before[3], after[3];
    r->GetActiveCamera()->GetPosition(before);
    QWidget* surface = vp->surfaceWidget();
    auto send = [&](QEvent::Type t, QPointF p, Qt::MouseButton b, Qt::MouseButtons bs) {
      QMouseEvent e(t, p, surface->mapToGlobal(p), b, bs, Qt::NoModifier);
      QApplication::sendEvent(surface, &e);
    };
    send(QEvent::MouseButtonPress, {100, 100}, Qt::LeftButton, Qt::LeftButton);
    for (int i = 1; i <= 8; ++i)
      send(QEvent::MouseMove, QPointF(100 + 10 * i, 100), Qt::NoButton, Qt::LeftButton);
    send(QEvent::MouseButtonRelease, {180, 100}, Qt::LeftButton, Qt::NoButton);
    r->GetActiveCamera()->GetPosition(after);
    QVERIFY(std::hypot(after[0] - before[0], after[1] - before[1], after[2] - before[2]) > 0.1);
    QTest::qWait(50);
    QVERIFY(vp->grabImage() != img);
    QCOMPARE(errors->errors, 0);
  }
};

QTEST_MAIN(ViewportOffscreenTest)
#include "test_viewport_offscreen.moc"
