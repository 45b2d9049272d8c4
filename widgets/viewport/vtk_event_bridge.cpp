#include "widgets/viewport/vtk_event_bridge.h"

#include <vtkCommand.h>
#include <vtkRenderWindow.h>  // the VTK_CURSOR_ shapes
#include <vtkRenderWindowInteractor.h>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QWheelEvent>
#include <QWidget>

namespace s4d::ui {
namespace {

void setPointerInfo(vtkRenderWindowInteractor* iren, const QPointF& pos, Qt::KeyboardModifiers mods,
                    double dpr, int repeat) {
  iren->SetEventInformationFlipY(
      static_cast<int>(pos.x() * dpr + 0.5), static_cast<int>(pos.y() * dpr + 0.5),
      (mods & Qt::ControlModifier) ? 1 : 0, (mods & Qt::ShiftModifier) ? 1 : 0, 0, repeat);
  iren->SetAltKey((mods & Qt::AltModifier) ? 1 : 0);
}

unsigned long buttonEvent(Qt::MouseButton button, bool press) {
  switch (button) {
    case Qt::LeftButton:
      return press ? vtkCommand::LeftButtonPressEvent : vtkCommand::LeftButtonReleaseEvent;
    case Qt::MiddleButton:
      return press ? vtkCommand::MiddleButtonPressEvent : vtkCommand::MiddleButtonReleaseEvent;
    case Qt::RightButton:
      return press ? vtkCommand::RightButtonPressEvent : vtkCommand::RightButtonReleaseEvent;
    default:
      return vtkCommand::NoEvent;
  }
}

const char* keySym(int key) {
  switch (key) {
    case Qt::Key_Left:
      return "Left";
    case Qt::Key_Right:
      return "Right";
    case Qt::Key_Up:
      return "Up";
    case Qt::Key_Down:
      return "Down";
    case Qt::Key_Escape:
      return "Escape";
    case Qt::Key_Return:
      return "Return";
    case Qt::Key_Space:
      return "space";
    case Qt::Key_Shift:
      return "Shift_L";
    case Qt::Key_Control:
      return "Control_L";
    default:
      return nullptr;
  }
}

}  // namespace

bool VtkEventBridge::forward(QEvent* event, vtkRenderWindowInteractor* iren, double dpr) {
  if (!iren) return false;
  switch (event->type()) {
    case QEvent::MouseButtonPress:
    case QEvent::MouseButtonDblClick:
    case QEvent::MouseButtonRelease: {
      auto* e = static_cast<QMouseEvent*>(event);
      const bool press = event->type() != QEvent::MouseButtonRelease;
      const unsigned long id = buttonEvent(e->button(), press);
      if (id == vtkCommand::NoEvent) return false;
      setPointerInfo(iren, e->position(), e->modifiers(), dpr,
                     event->type() == QEvent::MouseButtonDblClick ? 1 : 0);
      iren->InvokeEvent(id, e);
      return true;
    }
    case QEvent::MouseMove: {
      auto* e = static_cast<QMouseEvent*>(event);
      setPointerInfo(iren, e->position(), e->modifiers(), dpr, 0);
      iren->InvokeEvent(vtkCommand::MouseMoveEvent, e);
      return true;
    }
    case QEvent::Wheel: {
      auto* e = static_cast<QWheelEvent*>(event);
      setPointerInfo(iren, e->position(), e->modifiers(), dpr, 0);
      wheelAccumulator_ += e->angleDelta().y();
      while (wheelAccumulator_ >= 120) {
        wheelAccumulator_ -= 120;
        iren->InvokeEvent(vtkCommand::MouseWheelForwardEvent, e);
      }
      while (wheelAccumulator_ <= -120) {
        wheelAccumulator_ += 120;
        iren->InvokeEvent(vtkCommand::MouseWheelBackwardEvent, e);
      }
      return true;
    }
    case QEvent::Enter:
      iren->InvokeEvent(vtkCommand::EnterEvent, event);
      return true;
    case QEvent::Leave:
      iren->InvokeEvent(vtkCommand::LeaveEvent, event);
      return true;
    case QEvent::KeyPress:
    case QEvent::KeyRelease: {
      auto* e = static_cast<QKeyEvent*>(event);
      const QString text = e->text();
      const char ascii = text.isEmpty() ? 0 : text.at(0).toLatin1();
      const char* sym = keySym(e->key());
      const QByteArray textSym = text.toLatin1();
      iren->SetKeyEventInformation((e->modifiers() & Qt::ControlModifier) ? 1 : 0,
                                   (e->modifiers() & Qt::ShiftModifier) ? 1 : 0, ascii,
                                   e->isAutoRepeat() ? 1 : 0,
                                   sym ? sym : (textSym.isEmpty() ? nullptr : textSym.constData()));
      iren->SetAltKey((e->modifiers() & Qt::AltModifier) ? 1 : 0);
      if (event->type() == QEvent::KeyPress) {
        iren->InvokeEvent(vtkCommand::KeyPressEvent, e);
        if (ascii) iren->InvokeEvent(vtkCommand::CharEvent, e);
      } else {
        iren->InvokeEvent(vtkCommand::KeyReleaseEvent, e);
      }
      return true;
    }
    default:
      return false;
  }
}

void showVtkCursor(QWidget* widget, void* callData) {
  const int shape = callData ? *static_cast<int*>(callData) : VTK_CURSOR_DEFAULT;
  switch (shape) {
    case VTK_CURSOR_HAND:
      widget->setCursor(Qt::PointingHandCursor);
      break;
    case VTK_CURSOR_CROSSHAIR:
      widget->setCursor(Qt::CrossCursor);
      break;
    case VTK_CURSOR_SIZEALL:
      widget->setCursor(Qt::SizeAllCursor);
      break;
    default:
      widget->unsetCursor();
      break;
  }
}

}  // namespace s4d::ui
