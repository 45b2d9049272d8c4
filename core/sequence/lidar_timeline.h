#pragma once
// The capture's LiDAR frames paired by time, never by position in a folder listing. One slot per
// frame the sensor recorded: the trajectory's poses when there is a trajectory, else the PCD
// names with the frames a gap in their times skipped put back (a step of k frame periods leaves
// k-1 empty slots). Each PCD file is placed in the slot whose time it matches within the
// tolerance; a slot no file matches is a gap, and a file no slot matches is unmatched. Slot
// indices are the LiDAR frame ids of labels frame_num, the human points and the ground truth,
// so a missing file leaves every other frame where it was.

#include <cstddef>
#include <string>
#include <vector>

#include "core/model/pose.h"

namespace s4d {

struct LidarTimeline {
  std::vector<double> times;                // per slot: the frame's capture time (seconds)
  std::vector<std::ptrdiff_t> fileOfSlot;   // per slot: index into the PCD list, -1 for a gap
  std::vector<std::size_t> gaps;            // slots without a file, ascending
  std::vector<std::size_t> unmatchedFiles;  // PCD list indices no slot took, ascending
  double period = 0;                        // the median step between frames (seconds)
  double tolerance = 0;                     // how far a file's time may be from its slot's

  std::size_t size() const { return times.size(); }
  bool hasFile(std::size_t slot) const { return slot < fileOfSlot.size() && fileOfSlot[slot] >= 0; }
  // "2 gaps: frame 57 (t=1634710218.850), frame 90 (t=...)" (at most `listed` named); empty
  // when there is none.
  std::string gapText(std::size_t listed = 5) const;
};

// The median step of a time-sorted list (0.05 s, 20 Hz, with fewer than two times).
double medianFramePeriod(const std::vector<double>& sortedTimes);
// Index of the time in `sortedTimes` nearest to t (the earlier on a tie), or -1 when it is more
// than `tolerance` away (or t is not finite, or the list is empty).
int nearestTimeWithin(const std::vector<double>& sortedTimes, double t, double tolerance);
// "%.3f" seconds, as frame names and trajectory files write a time.
std::string frameTimeText(double seconds);

// How far two stamps of one LiDAR frame may be apart: a quarter of the frame period, at least
// 2 ms (names and trajectory times are "%.3f" seconds).
double framePairingTolerance(double period);

// Pairs the PCD times (sorted ascending) with the trajectory (time-sorted poses; empty when the
// sequence has none). The tolerance is a quarter of the period, at least 2 ms (both names are
// "%.3f" seconds).
LidarTimeline pairLidarFrames(const std::vector<double>& fileTimes, const Trajectory& trajectory);

}  // namespace s4d
