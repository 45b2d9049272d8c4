#include "widgets/viewport/vtk_gl_widget.h"

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkOpenGLFramebufferObject.h>
#include <vtkOpenGLState.h>
#include <vtkRendererCollection.h>
#include <QEvent>
#include <QOpenGLContext>
#include <QOpenGLExtraFunctions>
#include <QSurfaceFormat>

#include "widgets/viewport/interactor_style.h"

namespace s4d::ui {

void VtkGlWidget::prepareApplication() {
  // Step 1: OpenGL 3.2 core, double buffer, RGBA8, depth 8, no stencil, no multisampling
  // (Debian's default of 8 samples doubles the draw time on llvmpipe).
  QSurfaceFormat fmt;
  fmt.setRenderableType(QSurfaceFormat::OpenGL);
  fmt.setVersion(3, 2);
  fmt.setProfile(QSurfaceFormat::CoreProfile);
  fmt.setSwapBehavior(QSurfaceFormat::DoubleBuffer);
  fmt.setRedBufferSize(8);
  fmt.setGreenBufferSize(8);
  fmt.setBlueBufferSize(8);
  fmt.setAlphaBufferSize(8);
  fmt.setDepthBufferSize(8);
  fmt.setStencilBufferSize(0);
  fmt.setSamples(0);
  QSurfaceFormat::setDefaultFormat(fmt);
  // Debian's VTK loads GL through GLEW built for GLX.
  if (qEnvironmentVariableIsEmpty("QT_XCB_GL_INTEGRATION"))
    qputenv("QT_XCB_GL_INTEGRATION", "xcb_glx");
}

VtkGlWidget::VtkGlWidget(QWidget* parent)
    : QOpenGLWidget(parent),
      window_(vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New()),
      interactor_(vtkSmartPointer<vtkGenericRenderWindowInteractor>::New()) {
  // Step 2.
  setFocusPolicy(Qt::StrongFocus);
  setUpdateBehavior(QOpenGLWidget::NoPartialUpdate);
  setMouseTracking(true);
  connect(this, &QOpenGLWidget::resized, this, &VtkGlWidget::updateSize);

  // Not ready first: an interactor initialized while it is true crashes in GLEW init.
  window_->SetReadyForRendering(false);
  window_->SetFrameBlitModeToNoBlit();
  window_->SetMultiSamples(0);
  window_->AddObserver(vtkCommand::WindowMakeCurrentEvent, this, &VtkGlWidget::onMakeCurrent);
  window_->AddObserver(vtkCommand::WindowIsCurrentEvent, this, &VtkGlWidget::onIsCurrent);
  window_->AddObserver(vtkCommand::WindowFrameEvent, this, &VtkGlWidget::onFrame);
  window_->AddObserver(vtkCommand::CursorChangedEvent, this, &VtkGlWidget::onCursorChanged);

  interactor_->SetRenderWindow(window_);
  interactor_->AddObserver(vtkCommand::CreateTimerEvent, this, &VtkGlWidget::onCreateTimer);
  interactor_->AddObserver(vtkCommand::DestroyTimerEvent, this, &VtkGlWidget::onDestroyTimer);
  vtkTimer_.setSingleShot(true);
  connect(&vtkTimer_, &QTimer::timeout, this, [this] { interactor_->TimerEvent(); });
  interactor_->Initialize();
  auto style = vtkSmartPointer<StudioInteractorStyle>::New();
  interactor_->SetInteractorStyle(style);
}

VtkGlWidget::~VtkGlWidget() {
  // The context outlives this part of the object (QOpenGLWidget's destructor deletes it):
  // clean up now and stop listening, or its aboutToBeDestroyed would reach freed members.
  if (QOpenGLContext* ctx = context()) disconnect(ctx, nullptr, this, nullptr);
  makeCurrent();
  cleanupContext();
  doneCurrent();
  interactor_->SetRenderWindow(nullptr);
}

vtkGenericOpenGLRenderWindow* VtkGlWidget::renderWindow() const {
  return window_.Get();
}
vtkGenericRenderWindowInteractor* VtkGlWidget::interactor() const {
  return interactor_.Get();
}

void VtkGlWidget::requestRender() {
  renderPending_ = true;
  update();
}

void VtkGlWidget::onMakeCurrent(vtkObject*, unsigned long, void*) {
  // Step 3, THE TRAP: never QOpenGLWidget::makeCurrent() here. It would also bind Qt's
  // framebuffer behind VTK's cached binding, VTK would attach its buffers to Qt's
  // framebuffer and render black.
  if (context() && surface_) context()->makeCurrent(surface_);
}

void VtkGlWidget::onIsCurrent(vtkObject*, unsigned long, void* callData) {
  QOpenGLContext* current = QOpenGLContext::currentContext();
  *static_cast<bool*>(callData) =
      isValid() && current && current == context() && current->surface() == surface_;
}

void VtkGlWidget::onFrame(vtkObject*, unsigned long, void*) {
  // VTK rendered outside paintGL (e.g. during interaction): show the new image.
  if (!inPaint_) update();
}

void VtkGlWidget::onCursorChanged(vtkObject*, unsigned long, void* callData) {
  showVtkCursor(this, callData);
}

void VtkGlWidget::onCreateTimer(vtkObject*, unsigned long, void*) {
  vtkTimer_.start(10);
}
void VtkGlWidget::onDestroyTimer(vtkObject*, unsigned long, void*) {
  vtkTimer_.stop();
}

void VtkGlWidget::initializeGL() {
  // Step 4: framebuffer 0 is bound here in Qt 6.
  surface_ = context()->surface();
  vtkOpenGLState* state = window_->GetState();
  state->Reset();
  state->vtkglDepthFunc(GL_LEQUAL);
  window_->SetForceMaximumHardwareLineWidth(1);
  window_->SetReadyForRendering(true);
  window_->SetOwnContext(0);
  window_->OpenGLInitContext();
  // A new context after an old one went (moved into another top-level window):
  // cleanupContext disabled the interactor, and a disabled interactor never renders.
  interactor_->Enable();
  connect(
      context(), &QOpenGLContext::aboutToBeDestroyed, this,
      [this] {
        makeCurrent();
        cleanupContext();
      },
      Qt::DirectConnection);
  updateSize();
  renderPending_ = true;
}

void VtkGlWidget::updateSize() {
  // Step 5: VTK works in device pixels.
  const double dpr = devicePixelRatioF();
  const int w = static_cast<int>(width() * dpr + 0.5);
  const int h = static_cast<int>(height() * dpr + 0.5);
  interactor_->UpdateSize(w, h);
  window_->SetSize(w, h);
  window_->SetDPI(static_cast<int>(72 * dpr));
  renderPending_ = true;
}

void VtkGlWidget::paintGL() {
  // Step 6.
  if (!window_->GetReadyForRendering()) return;
  inPaint_ = true;
  vtkOpenGLState* state = window_->GetState();
  state->Reset();
  state->Push();
  state->vtkglDepthFunc(GL_LEQUAL);
  if (renderPending_) {
    renderPending_ = false;
    interactor_->Render();
  }
  QOpenGLWidget::makeCurrent();  // correct here: rebinds Qt's framebuffer
  QOpenGLExtraFunctions* f = context()->extraFunctions();
  f->glBindFramebuffer(GL_DRAW_FRAMEBUFFER, defaultFramebufferObject());
  const GLenum colour = GL_COLOR_ATTACHMENT0;
  f->glDrawBuffers(1, &colour);
  state->ResetFramebufferBindings();
  state->vtkglDisable(GL_SCISSOR_TEST);
  int rb[2] = {0, 0};
  if (auto* fbo = window_->GetRenderFramebuffer()) fbo->GetLastSize(rb);
  const double dpr = devicePixelRatioF();
  const int dw = static_cast<int>(width() * dpr + 0.5), dh = static_cast<int>(height() * dpr + 0.5);
  if (rb[0] > 0 && rb[1] > 0)
    window_->BlitDisplayFramebuffer(0, 0, 0, rb[0], rb[1], 0, 0, dw, dh, GL_COLOR_BUFFER_BIT,
                                    GL_LINEAR);
  // Qt composites with alpha: make the blitted image opaque.
  f->glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
  f->glClearColor(0, 0, 0, 1);
  f->glClear(GL_COLOR_BUFFER_BIT);
  f->glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  state->Pop();
  inPaint_ = false;
}

bool VtkGlWidget::event(QEvent* e) {
  // Step 7: input goes to VTK in device pixels, Y flipped.
  const bool forwarded = bridge_.forward(e, interactor_, devicePixelRatioF());
  const bool handled = QOpenGLWidget::event(e);
  if (forwarded && e->type() == QEvent::MouseButtonPress) setFocus(Qt::MouseFocusReason);
  return handled || forwarded;
}

void VtkGlWidget::cleanupContext() {
  if (!window_->GetReadyForRendering()) return;
  interactor_->Disable();
  window_->Finalize();
  window_->SetReadyForRendering(false);
}

}  // namespace s4d::ui
