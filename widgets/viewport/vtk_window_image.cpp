#include "widgets/viewport/vtk_window_image.h"

#include <vtkNew.h>
#include <vtkRenderWindow.h>
#include <vtkUnsignedCharArray.h>

#include <cstring>

namespace s4d::ui {

QImage vtkWindowImage(vtkRenderWindow* window, double devicePixelRatio) {
  const int* size = window->GetSize();
  const int w = size[0], h = size[1];
  if (w <= 0 || h <= 0) return {};
  vtkNew<vtkUnsignedCharArray> rgb;
  window->GetPixelData(0, 0, w - 1, h - 1, 0, rgb, 0);
  QImage img(w, h, QImage::Format_RGB888);
  const unsigned char* src = rgb->GetPointer(0);
  const std::size_t row = static_cast<std::size_t>(w) * 3;
  for (int y = 0; y < h; ++y)  // VTK rows start at the bottom
    std::memcpy(img.scanLine(h - 1 - y), src + static_cast<std::size_t>(y) * row, row);
  img.setDevicePixelRatio(devicePixelRatio);
  return img;
}

}  // namespace s4d::ui
