#include "core/detect/video_detection.h"

#include <chrono>
#include <string>

#include "core/base/error.h"
#include "core/video/video_reader.h"

namespace s4d::detect {

namespace {
using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
}  // namespace

double VideoDetectionResult::keyframesPerSecond() const {
  const double t = decodeSeconds + detectSeconds;
  return t > 0 ? double(keyframes.size()) / t : 0.0;
}

double VideoDetectionResult::framesPerSecond() const {
  const double t = decodeSeconds + detectSeconds;
  return t > 0 ? double(framesCovered) / t : 0.0;
}

VideoDetectionResult detectPeopleInVideo(VideoReader& video, PersonDetector& detector,
                                         const VideoDetectionOptions& options, JobContext* job) {
  const int count = video.frameCount();
  const int last = options.lastFrame < 0 ? count - 1 : options.lastFrame;
  if (options.stride < 1) throw InvalidArgument("detect: stride must be at least 1");
  if (count <= 0) throw FormatError(video.path().string(), "the video has no frames");
  if (options.firstFrame < 0 || last >= count || options.firstFrame > last)
    throw InvalidArgument("detect: frame range " + std::to_string(options.firstFrame) + ".." +
                          std::to_string(last) + " is outside the video's " +
                          std::to_string(count) + " frames");

  VideoDetectionResult result;
  result.framesCovered = last - options.firstFrame + 1;
  for (int f = options.firstFrame; f <= last; f += options.stride) result.keyframes.push_back(f);
  if (result.keyframes.back() != last) result.keyframes.push_back(last);

  std::vector<Detection> found;
  const std::size_t n = result.keyframes.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (job) {
      job->throwIfCancelled();
      job->reportProgress(double(i) / double(n), "detecting people");
    }
    const int f = result.keyframes[i];
    auto t0 = Clock::now();
    // Forward steps decode without seeking; a sequential read is cheapest at stride 1.
    ImageRgb8 image = video.position() == f - 1 ? video.nextFrame() : video.frame(f);
    result.decodeSeconds += secondsSince(t0);
    t0 = Clock::now();
    std::vector<Detection> people = detector.detect(image);
    result.detectSeconds += secondsSince(t0);
    for (Detection& d : people) {
      d.frame = f;
      d.trackId = -1;
      found.push_back(d);
    }
  }
  if (job) job->reportProgress(1.0, "detecting people");
  result.detections = options.interpolate ? interpolateBetweenKeyframes(found, result.keyframes,
                                                                        options.interpolation)
                                          : std::move(found);
  return result;
}

}  // namespace s4d::detect
