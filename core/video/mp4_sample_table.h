#pragma once
// Minimal reader of an MP4/MOV 'moov' box: for each track, the file offset and composition
// offset (ctts) of every sample. FFmpeg's public index only has decode timestamps; with this
// the reader gets presentation timestamps of B-frame streams without reading the media data.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace s4d::mp4 {

struct TrackSamples {
  std::uint32_t trackId = 0;
  std::string handler;  // "vide", "soun", ...
  std::uint32_t timescale = 0;
  std::vector<std::uint64_t> offsets;    // file offset of each sample (decode order)
  std::vector<std::int32_t> ctsOffsets;  // composition offset per sample; empty if no ctts
};

struct MovieSamples {
  bool fragmented = false;  // 'mvex' present: samples live in moof boxes, not listed here
  std::vector<TrackSamples> tracks;
};

// Reads the sample tables of `file`. Throws FormatError when the file has no readable moov
// or its tables are inconsistent (entry counts beyond the box, chunks without samples...).
MovieSamples readMovieSamples(const std::filesystem::path& file);

}  // namespace s4d::mp4
