// Accuracy on generated captures: known offsets and drift (ground_truth/sync.json), the
// automatic suggestions accepted as they are. Requirement: video and IMU offsets within
// 15 ms of the truth, drift within 100 ppm.
//
// The measurement over 5 seeds at 20 s (128 x 1024 LiDAR, 1920 x 1080 video) is gated:
//   S4D_MEASURE=1 test_sync --gtest_filter='SyncAccuracy.Measure*'
// S4D_SYNC_CACHE=DIR keeps the generated folders (DIR/seedN) for later runs;
// S4D_SYNC_SEQS=DIR1,DIR2,... measures existing generated folders instead.
// Measured 2026-12-13 (after 937c2a6) on `--headless synth --seconds 20 --seed N --lidar-beams 128`
// folders (default offsets, 1024 columns, 1920 x 1080), errors imu ms / imu ppm / video ms /
// video ppm (matched video jumps); seeds 6-8 were never looked at while changing the estimator:
//   1: -0.61 / 21.6 / -0.47 / 6.0 (4)     2: -0.32 / -11.1 / 0.35 / -27.7 (4)
//   3: -1.46 / 69.9 / -3.48 / 187.9 (4)   4: 0.35 / -67.0 / 2.04 / -204.0 (4)
//   5: -1.17 / 53.6 / -2.11 / 106.8 (4)   6: -0.17 / 84.8 / 1.30 / -22.3 (4)
//   7: -1.73 / 36.9 / -0.33 / -125.7 (4)  8: -0.75 / -40.2 / -1.57 / 32.0 (4)
// Offsets and the IMU drift meet the requirement; the video drift on 4 of 8 seeds. The limit is
// the timing noise per jump, and the script has 4 jumps (2 at each end, 17 s apart: the drift's
// standard error is the pair noise / 17.0 s). Per jump (rms over seeds 1-5): the LiDAR reference
// 1.11 ms (the feet band sampled by beam rings at 20 Hz; not its range noise, see
// MeasureNoiseFloor: seed 3's LiDAR alone costs its video 84 ppm), the video 1.19 ms (3 px
// keypoint noise: with the detector noise off the video apexes of seeds 1-3 are within 0.67 ms,
// 0.29 rms; the keypoint noise's Cramer-Rao bound is 0.6-1.2 ms per jump, 0.87 rms), so
// 1.63 ms per pair, 96 ppm of drift at one standard deviation.
// Real SLOPER4D captures run for minutes with their jumps at both ends, and the drift error falls
// as one over the span. At 60 s (`--headless synth --seconds 60 --seed N --lidar-beams 128`,
// default offsets; apexes at 1.10, 2.15, 58.10, 59.15 s), measured 2026-12-13 at 6732515 with
// S4D_SYNC_SEQS, every seed meets the requirement, errors imu ms / imu ppm / video ms / video ppm:
//   1: -0.62 / 10.3 / -0.51 / -0.3 (4)   2: -0.45 / 26.6 / 0.29 / 9.9 (4)
//   3: -1.33 / 34.9 / -3.25 / 50.1 (4)   4: 0.08 / 16.4 / 1.76 / 2.4 (4)
//   5: -0.97 / -2.7 / -2.00 / 27.2 (4)
// S4D_SYNC_SECONDS=60 makes MeasureFiveSeeds generate 60 s captures itself (2.1 GB each).
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/base/job.h"
#include "core/sync/sequence_sync.h"
#include "core/synth/generator.h"
#include "test_support.h"

namespace s4d::sync {
namespace {
namespace fs = std::filesystem;

struct StreamError {
  double offsetMs = 0, driftPpm = 0;
  std::size_t matched = 0;
  bool fitted = false;
};
struct SeedErrors {
  StreamError video, imu;
};

StreamError errorOf(const StreamSync& s, const nlohmann::json& truth) {
  StreamError e;
  e.matched = s.match.pairs.size();
  if (!s.fit) return e;
  e.fitted = true;
  const ClockModel& m = s.fit->clock.segments.front().model;
  e.offsetMs = (m.offset - truth[s.stream]["offset"].get<double>()) * 1e3;
  e.driftPpm = (m.drift - truth[s.stream]["drift"].get<double>()) * 1e6;
  return e;
}

SeedErrors measureFolder(const fs::path& dir) {
  std::ifstream f(dir / "ground_truth" / "sync.json");
  const nlohmann::json truth = nlohmann::json::parse(f);
  const SequenceSync s = synchronizeSequence(dir);
  if (std::getenv("S4D_SYNC_DEBUG")) {
    const double t0 = truth["lidar_start"];
    // Each pair's timing error against the nearest true apex on either clock (ms).
    const auto nearest = [](const nlohmann::json& apexes, double t) {
      double best = 1e300;
      for (const double a : apexes) best = std::abs(t - a) < std::abs(best) ? t - a : best;
      return best * 1e3;
    };
    for (const StreamSync* st : {&s.video, &s.imu}) {
      std::printf("%s (%s)\n", st->stream.c_str(), dir.string().c_str());
      for (const PeakPair& p : st->match.pairs)
        std::printf("  pair %.4f -> %.4f   error stream %+.2f ms lidar %+.2f ms\n", p.stream,
                    p.master - t0, nearest(truth["jump_apex"][st->stream], p.stream),
                    nearest(truth["jump_apex"]["lidar"], p.master));
      if (st->fit)
        for (const std::string& n : st->fit->notes) std::printf("  note: %s\n", n.c_str());
    }
  }
  return {errorOf(s.video, truth), errorOf(s.imu, truth)};
}

// The generator's 20 s capture of `seed` with the offsets varied per seed.
synth::SynthOptions fullOptions(std::uint64_t seed) {
  synth::SynthOptions o;  // 128 x 1024 LiDAR, 1920 x 1080 video at 30 fps
  const char* seconds = std::getenv("S4D_SYNC_SECONDS");
  o.seconds = seconds ? std::atof(seconds) : 20.0;
  o.seed = seed;
  o.videoOffset = 0.1 + 0.08 * seed;  // the video starts before the first crouch
  o.imuOffset = -1.0 - 0.2 * seed;
  return o;
}

void expectWithinRequirement(const SeedErrors& e, const std::string& what) {
  for (const auto& [name, s] : {std::pair{"video", e.video}, std::pair{"imu", e.imu}}) {
    ASSERT_TRUE(s.fitted) << what << " " << name << ": no clock fitted";
    EXPECT_GE(s.matched, 4u) << what << " " << name;
    EXPECT_LT(std::abs(s.offsetMs), 15.0) << what << " " << name << " offset error (ms)";
    EXPECT_LT(std::abs(s.driftPpm), 100.0) << what << " " << name << " drift error (ppm)";
  }
}

// One 20 s capture at the real scanner's resolution (128 beams x 1024 columns) with a small
// video (the video's timing is the same at 320 x 180: the detector noise scales with the
// image) meets the requirement with margin: seed 1, default offsets, measured video -0.47 ms
// 6.0 ppm, IMU -0.61 ms 21.6 ppm. Not every seed does (see the table above); 256 columns
// (lightSynthOptions) time the LiDAR jumps too coarsely (IMU drift 200-340 ppm off).
TEST(SyncAccuracy, TwentySecondCaptureMeetsTheRequirement) {
  test::TempDir temp("sync");
  const char* cache = std::getenv("S4D_SYNC_CACHE");  // keeps the folder for later runs
  const fs::path dir = cache ? fs::path(cache) / "c1" : temp.path();
  synth::SynthOptions o = synth::lightSynthOptions(20);
  o.seed = 1;
  o.lidarBeams = 128;
  o.lidarColumns = 1024;
  if (!fs::exists(dir / "ground_truth" / "sync.json")) {
    NullJobContext job;
    synth::generateCapture(o, dir, job);
  }
  const SeedErrors e = measureFolder(dir);
  std::printf("seed 1: video offset %.2f ms drift %.1f ppm; imu offset %.2f ms drift %.1f ppm\n",
              e.video.offsetMs, e.video.driftPpm, e.imu.offsetMs, e.imu.driftPpm);
  expectWithinRequirement(e, "seed 1");
}

TEST(SyncAccuracy, MeasureFiveSeeds) {
  if (!std::getenv("S4D_MEASURE")) GTEST_SKIP() << "set S4D_MEASURE=1 to measure 5 seeds";
  std::vector<std::pair<std::string, fs::path>> folders;
  std::unique_ptr<test::TempDir> temp;
  if (const char* list = std::getenv("S4D_SYNC_SEQS")) {
    std::stringstream ss(list);
    for (std::string item; std::getline(ss, item, ',');) folders.push_back({item, item});
  } else {
    const char* cache = std::getenv("S4D_SYNC_CACHE");
    if (!cache) temp = std::make_unique<test::TempDir>("syncmeasure");
    const fs::path root = cache ? fs::path(cache) : temp->path();
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const fs::path d = root / ("seed" + std::to_string(seed));
      if (!fs::exists(d / "ground_truth" / "sync.json")) {
        NullJobContext job;
        synth::generateCapture(fullOptions(seed), d, job);
      }
      folders.push_back({"seed " + std::to_string(seed), d});
    }
  }
  std::printf("%-24s %10s %10s %10s %10s\n", "capture", "imu ms", "imu ppm", "video ms",
              "video ppm");
  for (const auto& [name, dir] : folders) {
    const SeedErrors e = measureFolder(dir);
    std::printf("%-24s %10.2f %10.1f %10.2f %10.1f   (matched %zu/%zu)\n", name.c_str(),
                e.imu.offsetMs, e.imu.driftPpm, e.video.offsetMs, e.video.driftPpm, e.imu.matched,
                e.video.matched);
    expectWithinRequirement(e, name);
  }
}

// Where the per-jump timing error comes from: the same captures (seeds S4D_FLOOR_SEEDS, default
// 1,2,3; 128 x 1024 LiDAR, 320 x 180 video) with one noise source switched off at a time.
//   S4D_MEASURE=1 S4D_SYNC_DEBUG=1 test_sync --gtest_filter='SyncAccuracy.MeasureNoiseFloor'
TEST(SyncAccuracy, MeasureNoiseFloor) {
  if (!std::getenv("S4D_MEASURE")) GTEST_SKIP() << "set S4D_MEASURE=1 to measure";
  const char* cache = std::getenv("S4D_SYNC_CACHE");
  std::unique_ptr<test::TempDir> temp;
  if (!cache) temp = std::make_unique<test::TempDir>("syncfloor");
  const fs::path root = cache ? fs::path(cache) : temp->path();
  const char* seedList = std::getenv("S4D_FLOOR_SEEDS");
  std::stringstream ss(seedList ? seedList : "1,2,3");
  for (std::string item; std::getline(ss, item, ',');) {
    const std::uint64_t seed = std::stoull(item);
    for (const std::string variant : {"all", "nodetnoise", "norangenoise"}) {
      synth::SynthOptions o = synth::lightSynthOptions(20);
      o.seed = seed;
      o.lidarBeams = 128;
      o.lidarColumns = 1024;
      if (variant == "nodetnoise") o.keypointNoise = o.boxNoise = 0;
      if (variant == "norangenoise") o.rangeNoise = 0;
      const fs::path d = root / ("floor" + item + "_" + variant);
      if (!fs::exists(d / "ground_truth" / "sync.json")) {
        NullJobContext job;
        synth::generateCapture(o, d, job);
      }
      const SeedErrors e = measureFolder(d);
      std::printf("seed %s %-14s imu %6.2f ms %7.1f ppm  video %6.2f ms %7.1f ppm (%zu/%zu)\n",
                  item.c_str(), variant.c_str(), e.imu.offsetMs, e.imu.driftPpm, e.video.offsetMs,
                  e.video.driftPpm, e.imu.matched, e.video.matched);
    }
  }
}

}  // namespace
}  // namespace s4d::sync
