#pragma once
// An 8-bit RGB image in a plain buffer (row-major, tightly packed: stride = 3 * width).
// Shared by the video decoder, the synthetic renderer and the GUI (which wraps it without copy).

#include <cstdint>
#include <vector>

namespace s4d {

struct ImageRgb8 {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  // size 3 * width * height

  ImageRgb8() = default;
  ImageRgb8(int w, int h) : width(w), height(h), pixels(static_cast<std::size_t>(3) * w * h, 0) {}
  bool empty() const { return width <= 0 || height <= 0; }
  std::uint8_t* row(int y) { return pixels.data() + static_cast<std::size_t>(3) * width * y; }
  const std::uint8_t* row(int y) const {
    return pixels.data() + static_cast<std::size_t>(3) * width * y;
  }
};

}  // namespace s4d
