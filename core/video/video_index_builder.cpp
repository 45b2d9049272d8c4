#include "core/video/video_index_builder.h"

#include <algorithm>
#include <cstring>
#include <optional>
#include <unordered_map>
#include <vector>

#include "core/base/error.h"
#include "core/base/limits.h"
#include "core/base/log.h"
#include "core/video/ffmpeg_common.h"
#include "core/video/mp4_sample_table.h"

namespace s4d::video_detail {
namespace {

// How many packets the sample-table prediction is checked against, read for real.
constexpr int kSelfCheckPackets = 48;

struct PacketInfo {
  std::int64_t pts = AV_NOPTS_VALUE, dts = AV_NOPTS_VALUE;
  std::int64_t pos = -1;
  bool key = false, discard = false;
};

bool isMov(AVFormatContext* fmt) {
  return std::strstr(fmt->iformat->name, "mov") != nullptr;
}

// Where av_seek_frame(BACKWARD) on `stream` lands for timestamp v: the first packet's dts.
std::optional<std::int64_t> landingDts(AVFormatContext* fmt, int stream, std::int64_t v) {
  if (av_seek_frame(fmt, stream, v, AVSEEK_FLAG_BACKWARD) < 0) return std::nullopt;
  auto pkt = ff::makePacket();
  while (av_read_frame(fmt, pkt.get()) >= 0) {
    const bool ours = pkt->stream_index == stream;
    const std::int64_t dts = pkt->dts;
    av_packet_unref(pkt.get());
    if (ours) return dts;
  }
  return std::nullopt;
}

// The MP4 demuxer takes a pts, subtracts a private per-stream constant (its min corrected pts
// plus dts shift) and searches the dts timeline: a keyframe's own pts can land a GOP early.
// The constant is measured by bisection on the real demuxer (seeks only, about 25 of them):
// the smallest v that lands on the second keyframe is that keyframe's dts plus the constant.
std::optional<std::int64_t> measureMovSeekOffset(AVFormatContext* fmt, int stream,
                                                 const std::vector<PacketInfo>& packets) {
  std::vector<std::size_t> keys;
  for (std::size_t i = 0; i < packets.size() && keys.size() < 2; ++i)
    if (packets[i].key && !packets[i].discard && packets[i].dts != AV_NOPTS_VALUE)
      keys.push_back(i);
  if (keys.size() < 2) return 0;  // one keyframe: every seek lands on it anyway
  const std::int64_t target = packets[keys[1]].dts;
  const AVRational tb = fmt->streams[stream]->time_base;
  const std::int64_t margin = av_rescale(10, tb.den, tb.num);  // the constant is far below 10 s
  std::int64_t lo = target - margin, hi = target + margin;     // lands(lo) false, lands(hi) true
  const auto lands = [&](std::int64_t v) {
    const auto d = landingDts(fmt, stream, v);
    return d && *d >= target;
  };
  if (lands(lo) || !lands(hi)) return std::nullopt;
  while (hi - lo > 1) {
    const std::int64_t mid = lo + (hi - lo) / 2;
    (lands(mid) ? hi : lo) = mid;
  }
  return hi - target;
}

// The timestamp that makes av_seek_frame(BACKWARD) land exactly on each packet (it is used
// for keyframes). Other demuxers seek by pts.
std::vector<std::int64_t> seekTimestamps(AVFormatContext* fmt, int stream,
                                         const std::vector<PacketInfo>& packets) {
  std::vector<std::int64_t> ts(packets.size());
  const std::optional<std::int64_t> movOffset =
      isMov(fmt) ? measureMovSeekOffset(fmt, stream, packets) : std::nullopt;
  for (std::size_t i = 0; i < packets.size(); ++i) {
    const auto& p = packets[i];
    if (movOffset && p.dts != AV_NOPTS_VALUE)
      ts[i] = p.dts + *movOffset;
    else
      ts[i] = p.pts != AV_NOPTS_VALUE ? p.pts : p.dts;
  }
  return ts;
}

VideoIndex emptyIndex(AVStream* st, VideoIndexSource source) {
  VideoIndex index;
  index.timeBaseNum = st->time_base.num;
  index.timeBaseDen = st->time_base.den;
  index.source = source;
  return index;
}

void requireIncreasing(const VideoIndex& index, const std::string& file) {
  for (std::size_t i = 1; i < index.frames.size(); ++i)
    if (index.frames[i].pts <= index.frames[i - 1].pts)
      throw FormatError(file, "two video frames share the timestamp " +
                                  std::to_string(index.frames[i].pts) + ": cannot order them");
}

// Packets in decode order whose pts give the presentation order (the normal case).
VideoIndex assembleFromPts(AVFormatContext* fmt, const std::vector<PacketInfo>& packets,
                           AVStream* st, VideoIndexSource source, const std::string& file) {
  VideoIndex index = emptyIndex(st, source);
  index.frames.reserve(packets.size());
  for (std::size_t i = 0; i < packets.size(); ++i) {
    const auto& p = packets[i];
    if (p.discard) continue;
    VideoFrameEntry e;
    e.pts = e.matchPts = p.pts;
    e.decodeOrder = static_cast<std::int32_t>(i);
    e.isKey = p.key;
    index.frames.push_back(e);
  }
  std::sort(index.frames.begin(), index.frames.end(),
            [](const VideoFrameEntry& a, const VideoFrameEntry& b) { return a.pts < b.pts; });
  requireIncreasing(index, file);
  index.finalize(seekTimestamps(fmt, static_cast<int>(st->index), packets));
  return index;
}

// Reads the first packets of `stream` for real and checks the prediction against them.
// Returns the constant pts shift FFmpeg applies (its dts_shift), or nothing on mismatch.
std::optional<std::int64_t> checkAgainstDemuxer(AVFormatContext* fmt, int stream,
                                                const std::vector<PacketInfo>& predicted) {
  auto pkt = ff::makePacket();
  std::optional<std::int64_t> shift;
  std::size_t j = 0;
  while (j < predicted.size() && j < static_cast<std::size_t>(kSelfCheckPackets)) {
    if (av_read_frame(fmt, pkt.get()) < 0) break;
    if (pkt->stream_index == stream) {
      const auto& p = predicted[j++];
      if (!shift) shift = pkt->pts - p.pts;
      const bool same =
          pkt->dts == p.dts && pkt->pts == p.pts + *shift && (pkt->pos < 0 || pkt->pos == p.pos);
      if (!same) {
        log::debug("video index: packet ", j - 1, " is pts ", pkt->pts, " dts ", pkt->dts,
                   ", the sample table predicted pts ", p.pts + *shift, " dts ", p.dts);
        av_packet_unref(pkt.get());
        return std::nullopt;
      }
    }
    av_packet_unref(pkt.get());
  }
  return shift.value_or(0);
}

enum class TableResult { Ok, Unavailable, NeedsDecode };

// FFmpeg's MP4 index (decode timestamps, keyframes, discards from edit lists) joined with the
// composition offsets of our own sample-table reader, matched by file offset.
TableResult packetsFromSampleTable(AVFormatContext* fmt, int stream, const std::string& file,
                                   std::vector<PacketInfo>& out) {
  AVStream* st = fmt->streams[stream];
  if (!isMov(fmt)) return TableResult::Unavailable;
  const int n = avformat_index_get_entries_count(st);
  if (n <= 0) return TableResult::Unavailable;
  mp4::MovieSamples movie;
  try {
    movie = mp4::readMovieSamples(file);
  } catch (const FormatError& e) {
    log::warning("video index: ", e.what(), "; scanning packets instead");
    return TableResult::Unavailable;
  }
  if (movie.fragmented) return TableResult::Unavailable;
  const auto track = std::find_if(movie.tracks.begin(), movie.tracks.end(), [&](const auto& t) {
    return t.trackId == static_cast<std::uint32_t>(st->id) && t.handler == "vide";
  });
  if (track == movie.tracks.end()) return TableResult::Unavailable;
  const bool hasCts = !track->ctsOffsets.empty();
  std::vector<std::pair<std::uint64_t, std::int32_t>> ctsByOffset;
  if (hasCts) {
    ctsByOffset.reserve(track->offsets.size());
    for (std::size_t i = 0; i < track->offsets.size(); ++i)
      ctsByOffset.emplace_back(track->offsets[i], track->ctsOffsets[i]);
    std::sort(ctsByOffset.begin(), ctsByOffset.end());
  }
  const std::int64_t fileSize = avio_size(fmt->pb);
  out.assign(n, PacketInfo{});
  int beyondEnd = 0;
  for (int i = 0; i < n; ++i) {
    const AVIndexEntry* e = avformat_index_get_entry(st, i);
    if (!e) return TableResult::Unavailable;
    std::int64_t cts = 0;
    if (hasCts) {
      auto it = std::lower_bound(ctsByOffset.begin(), ctsByOffset.end(),
                                 std::make_pair(static_cast<std::uint64_t>(e->pos), INT32_MIN));
      if (it == ctsByOffset.end() || it->first != static_cast<std::uint64_t>(e->pos))
        return TableResult::Unavailable;
      cts = it->second;
    }
    auto& p = out[i];
    p.dts = e->timestamp;
    p.pts = e->timestamp + cts;
    p.pos = e->pos;
    p.key = (e->flags & AVINDEX_KEYFRAME) != 0;
    p.discard = (e->flags & AVINDEX_DISCARD_FRAME) != 0;
    if (fileSize > 0 && e->pos + e->size > fileSize) {
      p.discard = true;  // its data is not in the file (truncated): not a frame we can show
      ++beyondEnd;
    }
  }
  if (beyondEnd > 0)
    log::warning(file, ": ", beyondEnd, " of ", n,
                 " video samples lie beyond the end of the file (truncated); they are left out");
  const auto shift = checkAgainstDemuxer(fmt, stream, out);
  if (!shift) return TableResult::Unavailable;
  for (auto& p : out) p.pts += *shift;
  // B-frames but no composition offsets: the stored pts are decode times, they cannot order
  // the pictures (seen in files written by some streaming tools).
  if (!hasCts && st->codecpar->video_delay > 0) return TableResult::NeedsDecode;
  return TableResult::Ok;
}

void seekToStart(AVFormatContext* fmt, int stream, AVCodecContext* dec) {
  // A timestamp before everything with BACKWARD lands on the first packet.
  if (av_seek_frame(fmt, stream, INT64_MIN + 1, AVSEEK_FLAG_BACKWARD) < 0)
    av_seek_frame(fmt, -1, 0, AVSEEK_FLAG_BACKWARD | AVSEEK_FLAG_BYTE);
  if (dec) avcodec_flush_buffers(dec);
}

// Reads every packet of the stream once (other streams are skipped, nothing is decoded).
// Progress of a scan by file position; checks for cancellation every few hundred packets.
void reportScan(JobContext& job, AVFormatContext* fmt, std::int64_t pos, std::size_t count,
                double begin, double end, const char* stage) {
  if (count % 256 != 0) return;
  job.throwIfCancelled();
  const std::int64_t size = avio_size(fmt->pb);
  if (size > 0 && pos >= 0)
    job.reportProgress(begin + (end - begin) * std::min(1.0, double(pos) / double(size)), stage);
}

std::vector<PacketInfo> scanPackets(AVFormatContext* fmt, int stream, const std::string& file,
                                    JobContext& job, double begin, double end) {
  std::vector<AVDiscard> saved(fmt->nb_streams);
  for (unsigned i = 0; i < fmt->nb_streams; ++i) {
    saved[i] = fmt->streams[i]->discard;
    if (static_cast<int>(i) != stream) fmt->streams[i]->discard = AVDISCARD_ALL;
  }
  seekToStart(fmt, stream, nullptr);
  std::vector<PacketInfo> packets;
  auto pkt = ff::makePacket();
  int ret;
  while ((ret = av_read_frame(fmt, pkt.get())) >= 0) {
    if (pkt->stream_index == stream) {
      PacketInfo p;
      p.pts = pkt->pts;
      p.dts = pkt->dts;
      p.pos = pkt->pos;
      p.key = (pkt->flags & AV_PKT_FLAG_KEY) != 0;
      p.discard = (pkt->flags & AV_PKT_FLAG_DISCARD) != 0;
      packets.push_back(p);
      try {
        reportScan(job, fmt, pkt->pos, packets.size(), begin, end, "indexing video");
      } catch (...) {
        av_packet_unref(pkt.get());
        for (unsigned i = 0; i < fmt->nb_streams; ++i) fmt->streams[i]->discard = saved[i];
        throw;
      }
    }
    av_packet_unref(pkt.get());
  }
  if (ret != AVERROR_EOF) log::warning(file, ": packet scan stopped early: ", ff::errorText(ret));
  for (unsigned i = 0; i < fmt->nb_streams; ++i) fmt->streams[i]->discard = saved[i];
  return packets;
}

bool ptsCanOrderFrames(const std::vector<PacketInfo>& packets, AVStream* st) {
  bool allEqualDts = true;
  for (const auto& p : packets) {
    if (p.pts == AV_NOPTS_VALUE) return false;
    allEqualDts = allEqualDts && p.pts == p.dts;
  }
  return !(allEqualDts && st->codecpar->video_delay > 0);
}

// Decodes every frame once: presentation order is the decoder's output order.
VideoIndex decodeScan(AVFormatContext* fmt, AVCodecContext* dec, int stream,
                      const std::string& file, JobContext& job) {
  AVStream* st = fmt->streams[stream];
  log::warning(file,
               ": timestamps cannot order the frames (B-frames without composition "
               "offsets); indexing by decoding every frame once");
  const std::vector<PacketInfo> packets = scanPackets(fmt, stream, file, job, 0.0, 0.2);
  std::unordered_map<std::int64_t, std::int32_t> packetByPts;
  for (std::size_t i = 0; i < packets.size(); ++i) {
    if (packets[i].pts == AV_NOPTS_VALUE || !packetByPts.emplace(packets[i].pts, i).second)
      throw FormatError(file, "video packets lack unique timestamps: cannot index frames exactly");
  }
  seekToStart(fmt, stream, dec);
  VideoIndex index = emptyIndex(st, VideoIndexSource::DecodeScan);
  auto pkt = ff::makePacket();
  auto frame = ff::makeFrame();
  bool draining = false;
  long errors = 0;
  const auto collect = [&] {
    while (avcodec_receive_frame(dec, frame.get()) >= 0) {
      const auto it = packetByPts.find(ff::frameTimestamp(frame.get()));
      if (it != packetByPts.end() && !packets[it->second].discard) {
        VideoFrameEntry e;
        e.matchPts = it->first;
        e.decodeOrder = it->second;
        e.isKey = packets[it->second].key;
        index.frames.push_back(e);
      }
      av_frame_unref(frame.get());
    }
  };
  while (!draining) {
    if (av_read_frame(fmt, pkt.get()) < 0) {
      draining = true;
      avcodec_send_packet(dec, nullptr);
    } else if (pkt->stream_index == stream) {
      if (avcodec_send_packet(dec, pkt.get()) < 0) ++errors;
      const std::int64_t pos = pkt->pos;
      av_packet_unref(pkt.get());
      reportScan(job, fmt, pos, index.frames.size() + 1, 0.2, 1.0, "decoding video to index it");
    } else {
      av_packet_unref(pkt.get());
      continue;
    }
    collect();
  }
  avcodec_flush_buffers(dec);
  if (errors > 0) log::warning(file, ": ", errors, " packets failed to decode while indexing");
  // Presentation times: the frames' own timestamps, sorted (they are decode times here).
  std::vector<std::int64_t> times;
  times.reserve(index.frames.size());
  for (const auto& e : index.frames) times.push_back(e.matchPts);
  std::sort(times.begin(), times.end());
  for (std::size_t i = 0; i < times.size(); ++i) index.frames[i].pts = times[i];
  requireIncreasing(index, file);
  index.finalize(seekTimestamps(fmt, static_cast<int>(st->index), packets));
  return index;
}

}  // namespace

VideoIndex buildVideoIndex(AVFormatContext* fmt, AVCodecContext* dec, int stream,
                           const std::string& file, JobContext& job) {
  AVStream* st = fmt->streams[stream];
  std::vector<PacketInfo> packets;
  const TableResult table = packetsFromSampleTable(fmt, stream, file, packets);
  if (table == TableResult::Ok)
    return assembleFromPts(fmt, packets, st, VideoIndexSource::SampleTable, file);
  if (table == TableResult::Unavailable) {
    packets = scanPackets(fmt, stream, file, job, 0.0, 1.0);
    if (packets.empty()) throw FormatError(file, "the video stream has no packets");
    limits::checkAllocation(file, packets.size(), sizeof(VideoFrameEntry), "video index");
    if (ptsCanOrderFrames(packets, st))
      return assembleFromPts(fmt, packets, st, VideoIndexSource::PacketScan, file);
  }
  return decodeScan(fmt, dec, stream, file, job);
}

}  // namespace s4d::video_detail
