#pragma once
// Trackball camera without VTK's single-letter key bindings ('3' toggles stereo, 'w'
// wireframe, 'e' exits...), which would fight the studio's own shortcuts. Only 'r'
// (reset camera) is kept.

#include <vtkInteractorStyleTrackballCamera.h>

namespace s4d::ui {

class StudioInteractorStyle : public vtkInteractorStyleTrackballCamera {
 public:
  static StudioInteractorStyle* New();
  vtkTypeMacro(StudioInteractorStyle, vtkInteractorStyleTrackballCamera);
  void OnChar() override;
  void OnKeyPress() override {}
};

}  // namespace s4d::ui
