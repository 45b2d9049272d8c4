#pragma once
// The studio's 3D view. It picks a rendering backend from the platform (see
// ../shared/DESIGN.md): an OpenGL widget on xcb, VTK offscreen rendering into an image when
// Qt has no OpenGL widgets but an X display exists, and a placeholder otherwise. Layers add
// their actors to renderer() whatever the backend, so the data side is testable anywhere.

#include <vtkSmartPointer.h>
#include <QImage>
#include <QWidget>

class vtkRenderer;
class vtkRenderWindow;
class vtkRenderWindowInteractor;
class QLabel;
class QTimer;

namespace s4d::ui {

class VtkGlWidget;
class VtkNativeWidget;
class VtkOffscreenWidget;

class ViewportWidget : public QWidget {
  Q_OBJECT
 public:
  enum class Backend { OpenGL, Offscreen, Placeholder };
  enum class ViewDirection { Top, Front, Side };

  // The backend this process can use: decided by QGuiApplication::platformName() and
  // whether an X display can be opened.
  static Backend chooseBackend();
  static QString backendName(Backend backend);

  explicit ViewportWidget(QWidget* parent = nullptr);
  ViewportWidget(Backend backend, QWidget* parent);

  Backend backend() const { return backend_; }
  vtkRenderer* renderer() const;
  vtkRenderWindow* renderWindow() const;          // null for the placeholder
  vtkRenderWindowInteractor* interactor() const;  // null for the placeholder
  QWidget* surfaceWidget() const { return surface_; }

  void requestRender();
  // Holds renders back until releaseRenders(), or `deadlineMs` after the first hold, whichever
  // comes first: a playhead step waits for its frame's pieces (cloud, bodies) and draws once
  // instead of once per piece. Holding again while held keeps the first deadline.
  void holdRenders(int deadlineMs);
  void releaseRenders();
  bool rendersHeld() const { return held_; }
  // A render was asked for and not drawn yet (held, or queued for the OpenGL view).
  bool renderPending() const { return heldRender_ || glRenderQueued_; }
  void resetCamera();
  void setViewDirection(ViewDirection direction);
  // The last rendered image (for tests and screenshots); null for the placeholder.
  QImage grabImage();

 signals:
  void rendered();  // the OpenGL view drew and showed a frame

 private:
  Backend backend_;
  vtkSmartPointer<vtkRenderer> renderer_;
  VtkGlWidget* gl_ = nullptr;          // OpenGL backend, S4D_VIEWPORT=qopenglwidget
  VtkNativeWidget* native_ = nullptr;  // OpenGL backend, default
  VtkOffscreenWidget* offscreen_ = nullptr;
  QLabel* placeholder_ = nullptr;
  QWidget* surface_ = nullptr;
  QTimer* holdTimer_ = nullptr;
  bool held_ = false, heldRender_ = false, glRenderQueued_ = false;
};

}  // namespace s4d::ui
