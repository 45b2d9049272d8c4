#pragma once
// The frame index of one video stream: every frame in presentation order with its timestamp,
// its keyframe flag and where decoding must start to reach it. Built once at open (from the
// container's sample table, or a packet scan) and saved to a cache file so reopening is fast.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace s4d {

struct VideoFrameEntry {
  std::int64_t pts = 0;          // presentation timestamp (stream time base), increasing
  std::int64_t matchPts = 0;     // timestamp the decoder attaches to this frame (usually == pts)
  std::int64_t seekTs = 0;       // demuxer timestamp that seeks to `keyFrame`'s packet
  std::int32_t decodeOrder = 0;  // position of this frame's packet in decode order
  std::int32_t keyFrame = 0;     // display index of the keyframe decoding starts from
  bool isKey = false;            // this frame is a keyframe (random access point)
};

// How the index was obtained (stored in the cache, shown to the user for diagnostics).
enum class VideoIndexSource : std::int32_t {
  SampleTable = 0,  // the container's sample table (MP4/MOV), nothing read or decoded
  PacketScan = 1,   // every packet read once, none decoded
  DecodeScan = 2,   // every frame decoded once (timestamps were unusable for ordering)
};

class VideoIndex {
 public:
  std::vector<VideoFrameEntry> frames;  // presentation order
  int timeBaseNum = 1, timeBaseDen = 1;
  std::int64_t startPts = 0;  // pts of the first frame: frame times are relative to it
  VideoIndexSource source = VideoIndexSource::SampleTable;

  int frameCount() const { return static_cast<int>(frames.size()); }
  double timeBase() const { return static_cast<double>(timeBaseNum) / timeBaseDen; }
  // Seconds from the first frame to frame `index` (no range check: callers check).
  double seconds(int index) const { return (frames[index].pts - startPts) * timeBase(); }
  // Frame whose timestamp is nearest to `seconds` (ties go to the earlier frame); clamps to
  // the first/last frame; -1 when the index is empty.
  int frameIndexAt(double seconds) const;
  // Display index of the frame the decoder labels with `matchPts`, or -1 if none.
  int findByMatchPts(std::int64_t matchPts) const;

  // Fills keyFrame/seekTs from isKey/decodeOrder (used by the builders) and the lookup table.
  void finalize(const std::vector<std::int64_t>& seekTsByDecodeOrder);
  // Rebuilds the matchPts lookup table (after load).
  void rebuildLookup();

  // Cache file: binary, tied to the video's size and modification time.
  void save(const std::filesystem::path& cacheFile, std::uint64_t videoSize,
            std::int64_t videoMtimeNs) const;
  // Returns false (and leaves *this untouched) when the cache is missing, stale or unreadable.
  bool load(const std::filesystem::path& cacheFile, std::uint64_t videoSize,
            std::int64_t videoMtimeNs);

 private:
  std::vector<std::pair<std::int64_t, std::int32_t>> byMatchPts_;  // sorted (matchPts, index)
};

}  // namespace s4d
