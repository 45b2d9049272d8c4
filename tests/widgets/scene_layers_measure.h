#pragma once
// Issue 5's 3D-view figures, printed and never asserted (timings are no test): a 130k-point
// LiDAR frame and a body stepped 20 times, and a 20M-point scene map opened from its LOD cache
// (S4D_MEASURE_POINTS overrides the size; the map and its cache stay in /tmp/s4d_measure_scene).

namespace s4d::ui::testing {

// Runs inside a Qt Test function (it uses QVERIFY) with a QApplication and a display.
void measureFrameStepAndSceneOpen();

}  // namespace s4d::ui::testing
