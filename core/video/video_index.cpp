#include "core/video/video_index.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

#include "core/base/file_util.h"
#include "core/base/limits.h"
#include "core/base/log.h"

namespace s4d {
namespace {

constexpr char kMagic[8] = {'S', '4', 'D', 'V', 'I', 'D', 'X', '1'};
constexpr std::uint32_t kVersion = 2;  // 2: MP4 seekTs = dts + the demuxer's pts offset

struct CacheHeader {
  char magic[8];
  std::uint32_t version;
  std::int32_t source;
  std::uint64_t videoSize;
  std::int64_t videoMtimeNs;
  std::int32_t timeBaseNum, timeBaseDen;
  std::int64_t startPts;
  std::uint64_t frameCount;
};

// Fixed little-endian-on-disk record (the app only targets little-endian machines).
struct CacheRecord {
  std::int64_t pts, matchPts, seekTs;
  std::int32_t decodeOrder, keyFrame;
  std::int32_t isKey;
  std::int32_t pad;
};
static_assert(sizeof(CacheRecord) == 40);

}  // namespace

int VideoIndex::frameIndexAt(double sec) const {
  if (frames.empty()) return -1;
  if (!std::isfinite(sec)) return sec > 0 ? frameCount() - 1 : 0;
  const double ticks = sec / timeBase() + static_cast<double>(startPts);
  auto it = std::lower_bound(frames.begin(), frames.end(), ticks,
                             [](const VideoFrameEntry& e, double t) { return e.pts < t; });
  if (it == frames.begin()) return 0;
  if (it == frames.end()) return frameCount() - 1;
  const auto prev = it - 1;
  // Ties go to the earlier frame: the later one is chosen only when strictly nearer.
  return static_cast<int>((it->pts - ticks < ticks - prev->pts ? it : prev) - frames.begin());
}

int VideoIndex::findByMatchPts(std::int64_t matchPts) const {
  auto it = std::lower_bound(byMatchPts_.begin(), byMatchPts_.end(),
                             std::make_pair(matchPts, std::int32_t{-1}));
  if (it == byMatchPts_.end() || it->first != matchPts) return -1;
  return it->second;
}

void VideoIndex::rebuildLookup() {
  byMatchPts_.clear();
  byMatchPts_.reserve(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i)
    byMatchPts_.emplace_back(frames[i].matchPts, static_cast<std::int32_t>(i));
  std::sort(byMatchPts_.begin(), byMatchPts_.end());
}

void VideoIndex::finalize(const std::vector<std::int64_t>& seekTsByDecodeOrder) {
  startPts = frames.empty() ? 0 : frames.front().pts;
  // Keyframes sorted by decode order, with their display index.
  std::vector<std::pair<std::int32_t, std::int32_t>> keys;
  for (std::size_t i = 0; i < frames.size(); ++i)
    if (frames[i].isKey) keys.emplace_back(frames[i].decodeOrder, static_cast<std::int32_t>(i));
  std::sort(keys.begin(), keys.end());
  const auto seekTsOf = [&](std::int32_t decodeOrder) {
    return decodeOrder >= 0 && decodeOrder < static_cast<std::int32_t>(seekTsByDecodeOrder.size())
               ? seekTsByDecodeOrder[decodeOrder]
               : (seekTsByDecodeOrder.empty() ? 0 : seekTsByDecodeOrder.front());
  };
  for (std::size_t i = 0; i < frames.size(); ++i) {
    auto& f = frames[i];
    // The last keyframe before f in decode order that is not shown after f: frames shown
    // before their keyframe (open-GOP leading pictures) need the keyframe before it.
    auto pos = std::upper_bound(keys.begin(), keys.end(),
                                std::make_pair(f.decodeOrder, std::int32_t{INT32_MAX}));
    while (pos != keys.begin() && (pos - 1)->second > static_cast<std::int32_t>(i)) --pos;
    if (pos == keys.begin()) {
      // No usable keyframe before it: decode from the very start of the stream.
      f.keyFrame = 0;
      f.seekTs = seekTsOf(0);
    } else {
      f.keyFrame = (pos - 1)->second;
      f.seekTs = seekTsOf((pos - 1)->first);
    }
  }
  rebuildLookup();
}

void VideoIndex::save(const std::filesystem::path& cacheFile, std::uint64_t videoSize,
                      std::int64_t videoMtimeNs) const {
  CacheHeader h{};
  std::memcpy(h.magic, kMagic, sizeof kMagic);
  h.version = kVersion;
  h.source = static_cast<std::int32_t>(source);
  h.videoSize = videoSize;
  h.videoMtimeNs = videoMtimeNs;
  h.timeBaseNum = timeBaseNum;
  h.timeBaseDen = timeBaseDen;
  h.startPts = startPts;
  h.frameCount = frames.size();
  std::string data(sizeof h + frames.size() * sizeof(CacheRecord), '\0');
  std::memcpy(data.data(), &h, sizeof h);
  auto* out = reinterpret_cast<CacheRecord*>(data.data() + sizeof h);
  for (const auto& f : frames)
    *out++ = CacheRecord{f.pts, f.matchPts, f.seekTs, f.decodeOrder, f.keyFrame, f.isKey, 0};
  writeFileAtomic(cacheFile, data);
}

bool VideoIndex::load(const std::filesystem::path& cacheFile, std::uint64_t videoSize,
                      std::int64_t videoMtimeNs) {
  std::ifstream in(cacheFile, std::ios::binary | std::ios::ate);
  if (!in) return false;
  const auto fileSize = static_cast<std::uint64_t>(in.tellg());
  in.seekg(0);
  CacheHeader h{};
  if (fileSize < sizeof h || !in.read(reinterpret_cast<char*>(&h), sizeof h)) return false;
  if (std::memcmp(h.magic, kMagic, sizeof kMagic) != 0 || h.version != kVersion) return false;
  if (h.videoSize != videoSize || h.videoMtimeNs != videoMtimeNs) return false;  // stale
  if (h.timeBaseNum <= 0 || h.timeBaseDen <= 0 || h.source < 0 || h.source > 2) return false;
  if (h.frameCount == 0 || h.frameCount > (fileSize - sizeof h) / sizeof(CacheRecord) ||
      h.frameCount * sizeof(CacheRecord) != fileSize - sizeof h)
    return false;
  std::vector<CacheRecord> records(h.frameCount);
  if (!in.read(reinterpret_cast<char*>(records.data()),
               static_cast<std::streamsize>(records.size() * sizeof(CacheRecord))))
    return false;
  std::vector<VideoFrameEntry> loaded(records.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    const auto& r = records[i];
    if (r.keyFrame < 0 || static_cast<std::uint64_t>(r.keyFrame) >= records.size() ||
        (i > 0 && r.pts <= records[i - 1].pts))
      return false;  // corrupt cache: rebuild rather than trust it
    loaded[i] =
        VideoFrameEntry{r.pts, r.matchPts, r.seekTs, r.decodeOrder, r.keyFrame, r.isKey != 0};
  }
  frames = std::move(loaded);
  timeBaseNum = h.timeBaseNum;
  timeBaseDen = h.timeBaseDen;
  startPts = h.startPts;
  source = static_cast<VideoIndexSource>(h.source);
  rebuildLookup();
  return true;
}

}  // namespace s4d
