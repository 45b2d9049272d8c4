#include "widgets/video/qimage_from_rgb.h"

#include <vector>

namespace s4d::ui {

QImage toQImage(ImageRgb8 image) {
  if (image.empty()) return {};
  auto* buffer = new std::vector<std::uint8_t>(std::move(image.pixels));
  return QImage(buffer->data(), image.width, image.height, 3 * image.width, QImage::Format_RGB888,
                [](void* p) { delete static_cast<std::vector<std::uint8_t>*>(p); }, buffer);
}

}  // namespace s4d::ui
