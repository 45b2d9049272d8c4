#pragma once
// Wraps a core RGB image as a QImage without copying the pixels.

#include <QImage>

#include "core/model/image.h"

namespace s4d::ui {

// The QImage takes ownership of the pixel buffer; pass a copy to keep the original.
QImage toQImage(ImageRgb8 image);

}  // namespace s4d::ui
