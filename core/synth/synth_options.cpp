#include "core/synth/synth_options.h"

#include <cmath>
#include <string>

#include "core/base/error.h"

namespace s4d::synth {
namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw InvalidArgument("synth options: " + what);
}
bool finite(double v) {
  return std::isfinite(v);
}
}  // namespace

void SynthOptions::check() const {
  require(finite(seconds) && seconds >= kMinSeconds && seconds <= 3600,
          "seconds must be in [" + std::to_string(kMinSeconds) + ", 3600]");
  require(!sequenceName.empty() && sequenceName.find('/') == std::string::npos,
          "sequenceName must be a non-empty file name");
  require(lidarBeams >= 4 && lidarBeams <= 1024, "lidarBeams must be in [4, 1024]");
  require(lidarColumns >= 16 && lidarColumns <= 8192, "lidarColumns must be in [16, 8192]");
  require(finite(lidarRate) && lidarRate >= 1 && lidarRate <= 100,
          "lidarRate must be in [1, 100] Hz");
  require(finite(lidarVerticalFovDeg) && lidarVerticalFovDeg > 1 && lidarVerticalFovDeg < 180,
          "lidarVerticalFovDeg must be in (1, 180)");
  require(finite(lidarTiltDeg) && std::abs(lidarTiltDeg) <= 90,
          "lidarTiltDeg must be in [-90, 90]");
  require(finite(lidarMaxRange) && lidarMaxRange > 1, "lidarMaxRange must exceed 1 m");
  require(finite(rangeNoise) && rangeNoise >= 0 && rangeNoise < 1,
          "rangeNoise must be in [0, 1) m");
  require(finite(dropoutRate) && dropoutRate >= 0 && dropoutRate < 1,
          "dropoutRate must be in [0, 1)");
  require(finite(strayRate) && strayRate >= 0 && strayRate < 0.5, "strayRate must be in [0, 0.5)");
  require(videoWidth >= 64 && videoWidth <= 7680 && videoWidth % 2 == 0,
          "videoWidth must be even and in [64, 7680]");
  require(videoHeight >= 36 && videoHeight <= 4320 && videoHeight % 2 == 0,
          "videoHeight must be even and in [36, 4320]");
  require(finite(fps) && fps >= 1 && fps <= 240, "fps must be in [1, 240]");
  require(finite(videoOffset) && std::abs(videoOffset) < 60, "videoOffset must be within 60 s");
  require(finite(videoDrift) && std::abs(videoDrift) < 0.01, "videoDrift must be below 1%");
  require(finite(imuRate) && imuRate >= 10 && imuRate <= 1000, "imuRate must be in [10, 1000] Hz");
  require(finite(imuOffset) && std::abs(imuOffset) < 60, "imuOffset must be within 60 s");
  require(finite(imuDrift) && std::abs(imuDrift) < 0.01, "imuDrift must be below 1%");
  require(finite(imuPoseNoise) && imuPoseNoise >= 0 && imuPoseNoise < 0.5,
          "imuPoseNoise must be in [0, 0.5) rad");
  require(finite(imuHeadingDriftDegPerMin) && std::abs(imuHeadingDriftDegPerMin) < 90,
          "imuHeadingDriftDegPerMin must be below 90");
  require(finite(imuTranslationDriftPerSec) && imuTranslationDriftPerSec >= 0 &&
              imuTranslationDriftPerSec < 1,
          "imuTranslationDriftPerSec must be in [0, 1)");
  require(finite(boxNoise) && boxNoise >= 0 && boxNoise < 0.5, "boxNoise must be in [0, 0.5)");
  require(finite(keypointNoise) && keypointNoise >= 0 && keypointNoise < 100,
          "keypointNoise must be in [0, 100) px");
  require(finite(missRate) && missRate >= 0 && missRate < 1, "missRate must be in [0, 1)");
  require(finite(falsePositiveRate) && falsePositiveRate >= 0 && falsePositiveRate < 10,
          "falsePositiveRate must be in [0, 10)");
  require(passersBy >= 0 && passersBy <= 20, "passersBy must be in [0, 20]");
  require(threads >= 0 && threads <= 256, "threads must be in [0, 256]");
}

SynthOptions lightSynthOptions(double seconds) {
  SynthOptions o;
  o.seconds = seconds;
  o.lidarBeams = 32;
  o.lidarColumns = 256;
  o.videoWidth = 320;
  o.videoHeight = 180;
  return o;
}

}  // namespace s4d::synth
