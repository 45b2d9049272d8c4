#pragma once
// What `info` and the inspector report for one stream of a sequence.

#include <string>
#include <vector>

namespace s4d {

struct StreamSummary {
  std::string name;       // "lidar", "trajectory", "video", ...
  std::string path;       // file or folder, empty when absent
  bool present = false;
  std::size_t count = 0;  // frames, poses, detections...
  double begin = 0, end = 0;  // time span on the stream's own clock (seconds)
  double rate = 0;            // Hz, 0 when unknown
  std::vector<std::string> problems;
};

}  // namespace s4d
