// Trajectory text in every format the studio reads (SLOPER4D, TUM, KITTI, capture-time
// poses), and the format detection, from a file.
#include "core/formats/trajectory_io.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = s4d::fuzz::inputFile(data, size, "input.txt");
  s4d::fuzz::refusesOnlyWithFormatError([&] { s4d::detectTrajectoryFormat(file); });
  s4d::TrajectoryReadOptions options;
  options.kittiRateHz = 10.0;
  for (auto format : {s4d::TrajectoryFormat::Sloper4d, s4d::TrajectoryFormat::Tum,
                      s4d::TrajectoryFormat::Kitti, s4d::TrajectoryFormat::CaptureTimePose})
    s4d::fuzz::refusesOnlyWithFormatError([&] { s4d::readTrajectory(file, format, options); });
  return 0;
}
