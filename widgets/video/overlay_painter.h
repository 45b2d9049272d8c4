#pragma once
// Draws a frame's overlay primitives (core/overlay) with QPainter, in image pixels: the
// caller sets the transform from image to widget coordinates.

#include <QPainter>
#include <vector>

#include "core/overlay/overlay_primitives.h"

namespace s4d::ui {

struct OverlayPaintOptions {
  double pixelScale = 1.0;  // widget pixels per image pixel: keeps lines and points a fixed size
  double boxWidth = 2.0, boneWidth = 2.5, meshWidth = 1.0;  // widget pixels
  double pointSize = 2.5, keypointSize = 5.0;
  int meshAlpha = 150;  // filled mesh opacity (0..255): the picture stays visible below
  std::vector<int> highlightedTracks;  // boxes drawn white (picked)
  int hiddenTrack = -1;                // a box the video pane's editor draws itself
};

void paintOverlay(QPainter& painter, const overlay::FrameOverlay& overlay,
                  const OverlayPaintOptions& options = {});

}  // namespace s4d::ui
