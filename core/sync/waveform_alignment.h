#pragma once
// Sub-frame timing of a jump by its whole waveform: the IMU's foot height (100 Hz, the
// cleanest signal) is the template; a LiDAR or video foot signal (20 or 30 Hz) is matched
// to it as signal(t) = a + s * template(t - shift) over the jump (crouch, flight and
// landing). Using every frame of the jump instead of the few around the apex gives the
// stream's time of the template's apex to a few milliseconds, which the drift needs.

#include <vector>

namespace s4d::sync {

struct Waveform {
  std::vector<double> times;   // ascending, seconds on its own clock
  std::vector<double> values;  // NaN where there is no data
};

struct WaveformAlignOptions {
  double halfWindow = 0.45;    // seconds of template around its apex that are matched
  double searchRadius = 0.12;  // seconds around the guess searched for the best shift
  double step = 0.002;         // seconds between the shifts tried before refining
  int minSamples = 8;          // stream samples needed inside the window
  double minExplained = 0.5;   // share of the signal's variance the fit must explain
};

struct WaveformAlignment {
  bool valid = false;
  double time = 0;   // stream time that matches the template's `center`
  double rms = 0;    // residual of the affine fit, in the signal's units
  double scale = 0;  // s: signal units per template unit (> 0 when valid)
  int samples = 0;
};

// Finds the stream time matching template time `center`, searching around `guess` (a
// stream time). Invalid when too few samples overlap, or the best fit has no positive scale
// or explains too little of the signal (no jump there).
WaveformAlignment alignToTemplate(const Waveform& templ, double center, const Waveform& stream,
                                  double guess, const WaveformAlignOptions& options = {});

}  // namespace s4d::sync
