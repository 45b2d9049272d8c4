#include "core/overlay/overlay_primitives.h"

#include <cmath>

namespace s4d::overlay {

Rgb trackColour(int trackId) {
  // Hue steps of the golden ratio keep neighbouring IDs far apart on the colour wheel.
  const double hue = std::fmod(0.13 + 0.618033988749895 * std::max(0, trackId), 1.0) * 6.0;
  const double s = 0.75, v = 0.95;
  const int sector = static_cast<int>(hue) % 6;
  const double f = hue - std::floor(hue);
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r = v, g = t, b = p;
  switch (sector) {
    case 1:
      r = q, g = v, b = p;
      break;
    case 2:
      r = p, g = v, b = t;
      break;
    case 3:
      r = p, g = q, b = v;
      break;
    case 4:
      r = t, g = p, b = v;
      break;
    case 5:
      r = v, g = p, b = q;
      break;
    default:
      break;
  }
  auto byte = [](double x) { return static_cast<std::uint8_t>(std::lround(255 * x)); };
  return {byte(r), byte(g), byte(b)};
}

const std::vector<std::array<int, 2>>& cocoBones() {
  // nose 0, eyes 1-2, ears 3-4, shoulders 5-6, elbows 7-8, wrists 9-10, hips 11-12,
  // knees 13-14, ankles 15-16.
  static const std::vector<std::array<int, 2>> bones = {
      {15, 13}, {13, 11}, {16, 14}, {14, 12}, {11, 12}, {5, 11}, {6, 12}, {5, 6}, {5, 7}, {6, 8},
      {7, 9},   {8, 10},  {1, 2},   {0, 1},   {0, 2},   {1, 3},  {2, 4},  {3, 5}, {4, 6}};
  return bones;
}

}  // namespace s4d::overlay
