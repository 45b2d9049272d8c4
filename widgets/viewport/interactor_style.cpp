#include "widgets/viewport/interactor_style.h"

#include <vtkObjectFactory.h>
#include <vtkRenderWindowInteractor.h>

namespace s4d::ui {

vtkStandardNewMacro(StudioInteractorStyle);

void StudioInteractorStyle::OnChar() {
  vtkRenderWindowInteractor* iren = this->Interactor;
  if (!iren) return;
  const char key = iren->GetKeyCode();
  if (key == 'r' || key == 'R') vtkInteractorStyleTrackballCamera::OnChar();
}

}  // namespace s4d::ui
