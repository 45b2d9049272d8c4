#pragma once
// Per-stream summaries for `info` and the inspector: each reads its file with the format's
// own reader and reports counts, time span, rate and problems (never throws for bad data).

#include <filesystem>
#include <vector>

#include "core/sequence/stream_summary.h"

namespace s4d {

StreamSummary summarizePresence(const char* name, const std::filesystem::path& path);
// Reads `path` according to the stream `name` (video, mocap_bvh, imu_npz, labels, ...).
StreamSummary summarizeStream(const char* name, const std::filesystem::path& path);
// Count, span and average rate from sorted times.
void setTimes(StreamSummary& summary, const std::vector<double>& times);

}  // namespace s4d
