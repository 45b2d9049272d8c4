#pragma once
// Makes VTK errors and warnings test failures (as 3D Slicer's tests do): installs an output
// window that counts them; a test checks errorCount() at its end.

#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkSmartPointer.h>

#include <iostream>
#include <string>

class CountingOutputWindow : public vtkOutputWindow {
 public:
  static CountingOutputWindow* New();
  vtkTypeMacro(CountingOutputWindow, vtkOutputWindow);
  void DisplayErrorText(const char* t) override { ++errors; last = t; std::cerr << "VTK error: " << t << "\n"; }
  void DisplayWarningText(const char* t) override { ++errors; last = t; std::cerr << "VTK warning: " << t << "\n"; }
  void DisplayGenericWarningText(const char* t) override { DisplayWarningText(t); }
  void DisplayText(const char* t) override { std::cerr << t; }
  int errors = 0;
  std::string last;
};
inline vtkStandardNewMacro(CountingOutputWindow);

inline CountingOutputWindow* installVtkErrorGuard() {
  static vtkSmartPointer<CountingOutputWindow> window = vtkSmartPointer<CountingOutputWindow>::New();
  vtkOutputWindow::SetInstance(window);
  return window;
}
