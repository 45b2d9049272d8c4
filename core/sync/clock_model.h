#pragma once
// A stream's clock mapped to master time (the LiDAR clock, DESIGN.md):
//   t_master = (1 + drift) * t_stream + offset,
// piecewise when matched peaks show a frame drop (the stream lost time between them).

#include <string>
#include <vector>

namespace s4d::sync {

struct ClockModel {
  double offset = 0;  // seconds: master time at stream time 0
  double drift = 0;   // relative rate error of the stream clock
  double toMaster(double tStream) const { return (1 + drift) * tStream + offset; }
  double toStream(double tMaster) const { return (tMaster - offset) / (1 + drift); }
};

// The same event (a jump apex) seen on a stream's clock and on the master clock.
struct PeakPair {
  double stream = 0;
  double master = 0;
};

// Segments in stream time order; segment k applies from streamStart[k] (the first from
// -infinity) until the next one starts.
struct PiecewiseClock {
  struct Segment {
    double streamStart = 0;
    ClockModel model;
  };
  std::vector<Segment> segments;

  const ClockModel& modelAtStream(double tStream) const;
  double toMaster(double tStream) const { return modelAtStream(tStream).toMaster(tStream); }
  // Inverse: the segment whose master interval holds tMaster (the first one on overlaps).
  double toStream(double tMaster) const;
};

struct ClockFitOptions {
  // Fit the drift only when the pairs of a segment span at least this many stream seconds;
  // shorter spans give the drift from timing noise (5 ms over 3 s is 1700 ppm): drift 0.
  double minDriftSpan = 8.0;
  double maxAbsDrift = 2e-3;  // clock rates never err more (crystal oscillators: < 100 ppm)
  // A pair more than this (seconds, plus maxAbsDrift of the gap) off the model of the pairs
  // before it starts a new segment: the stream dropped frames in between. At least one frame
  // period of the stream (a video peak is timed to about a frame; 0.04 s covers 25 fps and up).
  double dropTolerance = 0.04;
  // A drop needs this many consecutive pairs that disagree with the model before them by the
  // same amount (within dropTolerance): one noisy peak is an outlier, not a lost segment.
  int minPairsAfterDrop = 2;
  bool detectFrameDrops = true;
};

struct ClockFit {
  PiecewiseClock clock;
  std::vector<double> residuals;  // per pair: master - clock.toMaster(stream), seconds
  std::vector<int> segmentOfPair;
  std::vector<std::string> notes;  // e.g. "drift not fitted: pairs span 3.2 s"
  double rms() const;
  bool frameDrop() const { return clock.segments.size() > 1; }
};

// Least squares per segment: offset from one pair, offset + drift from two or more.
// Pairs are sorted by stream time first. Throws InvalidArgument for no pairs, non-finite
// times, or two pairs at the same stream time with different master times.
ClockFit fitClock(std::vector<PeakPair> pairs, const ClockFitOptions& options = {});

// The public tools' resampling: the stream frame nearest to master time tMaster for a
// stream sampled at k / rate on its own clock; -1 when outside [0, frameCount).
long nearestStreamFrame(const PiecewiseClock& clock, double tMaster, double rate, long frameCount);

}  // namespace s4d::sync
