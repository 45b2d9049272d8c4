#pragma once
// Peaks of a sampled 1-D signal: local maxima with their topographic prominence (as
// scipy.signal.find_peaks defines it) and a sub-sample peak time from a parabola fit.

#include <cstddef>
#include <vector>

namespace s4d::sync {

struct SignalPeak {
  std::size_t index = 0;  // sample of the local maximum
  double time = 0;        // refined (sub-sample) time of the maximum
  double value = 0;       // signal at the sample
  double prominence = 0;  // height above the higher of the two surrounding minima
};

struct PeakFindOptions {
  double minProminence = 0.2;  // in signal units
  // Peaks closer than this (seconds) to a higher peak are dropped (0 = keep all).
  double minSeparation = 0.0;
};

// Local maxima of `values` sampled at increasing `times` (same length; NaN samples are
// gaps and never peaks). Plateaus count once (their middle sample). Returns peaks in time
// order with prominence >= options.minProminence; `time` is the sample time (see
// refinePeakTime for sub-sample times). Throws InvalidArgument on length mismatch or
// times that do not increase.
std::vector<SignalPeak> findPeaks(const std::vector<double>& times,
                                  const std::vector<double>& values,
                                  const PeakFindOptions& options = {});

struct PeakRefineOptions {
  // Samples within this many seconds of the peak sample enter the fit; when fewer than
  // three finite samples are there, the three nearest finite samples around it are used.
  double halfWindow = 0.15;
  // > 0: fit h(t) = h0 - curvature/2 (t - tp)^2 with this known curvature (9.81 for a
  // ballistic flight in metres); 0: a free least-squares parabola.
  double knownCurvature = 0.0;
};

// Sub-sample time of the maximum near sample `index` (parabolic interpolation by least
// squares). Falls back to the sample time when the fit is not a maximum or leaves the window.
double refinePeakTime(const std::vector<double>& times, const std::vector<double>& values,
                      std::size_t index, const PeakRefineOptions& options = {});

struct FlightApexOptions {
  // Samples within this many seconds of the current apex estimate enter the fit: inside a
  // jump's flight (0.5 s in the generator's script, 0.3-0.6 s for people), where the height
  // is exactly ballistic. A window centred on the estimate, not on the peak sample, keeps the
  // samples symmetric about the apex (a lopsided window biases the time).
  double halfWindow = 0.22;
  double curvature = 9.81;  // the known curvature (g in metres; g / body height in the image)
  int iterations = 4;       // re-centrings of the window
  int minSamples = 4;       // fewer finite samples in the window: the guess is returned
  // refineFlightApexTracks only: drop up to this many frames, one at a time, whose mean
  // residual exceeds outlierSigmas robust standard deviations (1.4826 MAD, at least
  // minOutlier) and refit; a frame whose camera pose is off (the scanner stepped between
  // two poses) shifts every point in it. 0 = off.
  int maxOutliers = 0;
  double outlierSigmas = 3.0;
  double minOutlier = 0.01;  // signal units (metres)
};

// Apex time of a ballistic flight near `guess` by least squares of
// h(t) = h0 - curvature/2 (t - tp)^2 with the known curvature (a line in h + c/2 x^2), the
// window re-centred on each new estimate. NaN values are gaps. Returns `guess` when the
// window holds too few samples or the estimate leaves the window.
double refineFlightApex(const std::vector<double>& times, const std::vector<double>& values,
                        double guess, const FlightApexOptions& options = {});

// The apex shared by several tracks of one rigid flight (e.g. a body's keypoints), each at its
// own height: track q follows h_q - curvature/2 (t - tp)^2. `tracks[q][i]` is track q at
// times[i] (NaN = gap); a track seen in only part of the window still counts, without the
// height jumps a per-frame mean over the tracks present would have. minSamples counts the
// frames where any track has a value. Returns `guess` as refineFlightApex does.
double refineFlightApexTracks(const std::vector<double>& times,
                              const std::vector<std::vector<double>>& tracks, double guess,
                              const FlightApexOptions& options = {});

}  // namespace s4d::sync
