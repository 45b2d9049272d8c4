#pragma once
// Helpers for the video tests: ffprobe as the reference, pattern videos that carry their
// frame index, pixel hashes.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/model/image.h"

namespace s4d::test {

struct ProbeEntry {
  std::int64_t pts = 0;
  std::int64_t dts = 0;
  bool key = false;
  bool discard = false;  // packets only: flag 'D'
};
// Frames of the first video stream, in decoder output order (ffprobe -show_frames).
std::vector<ProbeEntry> probeFrames(const std::filesystem::path& video);
// Packets of the first video stream, in file order (ffprobe -show_packets).
std::vector<ProbeEntry> probePackets(const std::filesystem::path& video);

// Runs the ffmpeg CLI with `args`; fails the test (returns false) when it fails.
bool runFfmpeg(const std::string& args);

// Pattern: the frame index as 12 bits, one vertical band of 40 px per bit (white = 1),
// least significant bit on the left. Frames are 480 px wide.
constexpr int kPatternBits = 12;
constexpr int kPatternBand = 40;
// ffmpeg -vf expression that draws the pattern of frame number N.
std::string patternFilter();
void drawPattern(ImageRgb8& image, int index);
// Reads the index back (threshold at mid grey, sampled at each band's centre); -1 if unclear.
int readPattern(const ImageRgb8& image);

std::uint64_t pixelHash(const ImageRgb8& image);

}  // namespace s4d::test
