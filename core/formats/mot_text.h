#pragma once
// MOTChallenge tracking text: one box per line,
//   frame,id,bb_left,bb_top,bb_width,bb_height,conf,x,y,z
// frames 1-based in the file (0-based in Detection), -1 for unused values. Lines may have
// 6 to 10 columns: MOT16+ ground truth uses columns 8 and 9 for class and visibility.
// Commas (with optional spaces) or plain whitespace separate the values.

#include <array>
#include <filesystem>
#include <vector>

#include "core/model/detection.h"

namespace s4d {

struct MotRecord {
  Detection detection;  // frame (0-based), trackId = id, box corners, score = conf
  // Columns 8, 9, 10 as written: world x, y, z (MOT15) or class, visibility (MOT16+ gt).
  std::array<double, 3> extra{-1.0, -1.0, -1.0};
  int columnCount = 10;  // columns of the source line; the writer keeps it
};

// Throws FormatError("<file>: line N: <problem>") for a column count outside 6..10, values
// that are not numbers or not finite, frames < 1, non-integer frame or id, negative sizes.
std::vector<MotRecord> readMotRecords(const std::filesystem::path& path);
// Just the detections (columns 1-7; conf is 1 when the line has only 6 columns).
std::vector<Detection> readMot(const std::filesystem::path& path);

struct MotWriteOptions {
  int decimals = 6;   // digits after the point at most; trailing zeros are dropped
  bool crlf = false;  // Windows line ends (the MOT15 files use them)
};
// Ten columns, world coordinates -1.
void writeMot(const std::filesystem::path& path, const std::vector<Detection>& detections,
              const MotWriteOptions& options = {});
// Each record with its own column count and extras.
void writeMotRecords(const std::filesystem::path& path, const std::vector<MotRecord>& records,
                     const MotWriteOptions& options = {});

}  // namespace s4d
